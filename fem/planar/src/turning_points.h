// The resonance traces' turning points (fem/planar, private): declared apart from planar_model.h so
// that a test can call it on traces it makes up, without the deal.II headers.
#pragma once

#include <usm/fem/planar.hpp>

namespace usm::fem::planar
{
/// The traces' turning points (local extrema of f, refined by a parabola in arclength) and the
/// sweeps' jump frequencies (resonance.cpp). A reversal of f at a point in full contact is none:
/// there the problem at fixed M^ is linear.
void find_turning_points(ResonanceResult &out);
} // namespace usm::fem::planar
