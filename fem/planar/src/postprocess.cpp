// Post-processing (fem/planar): the stator's mid-plane harmonic, mean and peak, the flexible
// rotor's harmonic, the contact zones, the F_N samples and the normal part of the power balance.
#include "planar_model.h"
#include "polynomials.h"

#include <deal.II/base/quadrature_lib.h>

#include <algorithm>

namespace usm::fem::planar
{
namespace
{
/// The first Fourier harmonic of a trace along the contact surface (cos and sin parts over the
/// wavelength L, 2/L int w cos kx dx), summed cell by cell: Gauss quadrature of the trace's
/// polynomial times cos/sin, exact to well below the traces' error for these orders.
class FirstHarmonic
{
public:
  FirstHarmonic(const double k, const double L, const int degree)
    : k(k)
    , L(L)
    , quadrature(std::max(8, 2 * degree + 4))
  {}

  /// adds one cell [x0, x0 + dx] whose trace has the monomial coefficients c in t = (x - x0)/dx
  void add_cell(const std::vector<double> &c, const double x0, const double dx)
  {
    for (unsigned int q = 0; q < quadrature.size(); ++q)
    {
      const double t = quadrature.point(q)[0], x = x0 + t * dx, w = quadrature.weight(q) * dx * 2.0 / L;
      cos_part += poly(c, t) * std::cos(k * x) * w, sin_part += poly(c, t) * std::sin(k * x) * w;
    }
  }

  double amplitude() const { return std::hypot(cos_part, sin_part); }

private:
  double          k, L;
  const QGauss<1> quadrature;
  double          cos_part = 0, sin_part = 0;
};
} // namespace

void PlanarModel::postprocess(const StatorHarmonic &harmonic)
{
  const double mean = postprocess_stator(harmonic);
  // contact zones, F_N samples
  if (now.contact)
    postprocess_contact(mean);
  result.n_dofs  = n_total;
  result.n_cells = triangulation.n_active_cells();
}

double PlanarModel::postprocess_stator(const StatorHarmonic &harmonic)
{
  const double L = scene.motor.wavelength_m;
  // mid-plane: mean, harmonic, peak
  double mean = 0, peak = 0;
  std::vector<double> xs, ws;
  for (const auto &cell : mid_cells)
  {
    const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
    const auto   c  = cell_trace(cell, tr_mid);
    for (int k = 0; k < 16; ++k)
    {
      const double t = (k + 0.5) / 16;
      xs.push_back(x0 + t * dx), ws.push_back(poly(c, t));
    }
    for (int k = 0; k <= degree; ++k)
      mean += c[k] / (k + 1) * dx / L;
  }
  for (double w : ws)
    peak = std::max(peak, std::abs(w - mean));
  result.stator_mean_m      = mean;
  result.stator_peak_m      = peak;
  result.stator_A1_m        = harmonic.A1;
  result.stator_B1_m        = harmonic.B1;
  result.stator_amplitude_m = harmonic.amplitude();
  result.moment_amplitude_n = solution(i_M);
  result.rotor_mean_m       = solution(i_wr) - mean;
  if (flexible())
  { // first harmonic of the rotor bottom's u_z (the upper trace of the contact pairs)
    FirstHarmonic rotor(d.k, L, degree);
    for (std::size_t p = 0; p < contact_pairs.size(); ++p)
    {
      const auto &cell = rotor_bottom_cells[p];
      rotor.add_cell(rotor_bottom_trace(p, 1), cell->vertex(0)[0], cell->vertex(1)[0] - cell->vertex(0)[0]);
    }
    result.rotor_amplitude_m = rotor.amplitude();
  }
  return mean;
}

void PlanarModel::postprocess_contact(const double mean)
{
  const double L = scene.motor.wavelength_m;
  std::vector<ContactZone> segs;
  std::vector<double>      end_force; // per segment: F_N at x_end from the cell inside it (the entry's jump, eq. 41)
  double total = 0, force_integral = 0, p_normal = 0, p_damp = 0, p_relax = 0;
  FirstHarmonic       stator_top(d.k, L, degree); // first harmonic of the stator top's u_z
  for (std::size_t p = 0; p < contact_pairs.size(); ++p)
  {
    const PairState ps = pair_state(p);
    const double x0 = ps.x0, dx = ps.dx;
    const auto &cc = ps.cc, &ff = ps.ff, &cs = ps.cs;
    std::vector<double> cuts = {0.0, 1.0};
    for (double t : roots_in_unit_interval(cc))
      cuts.push_back(t);
    if (!continuum())
      for (double t : roots_in_unit_interval(ff))
        cuts.push_back(t);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
    {
      const double tm = 0.5 * (cuts[s] + cuts[s + 1]);
      if (poly(cc, tm) > 0 && poly(ff, tm) > 0)
      {
        const double a = x0 + cuts[s] * dx, b = x0 + cuts[s + 1] * dx;
        if (!segs.empty() && std::abs(segs.back().x_end - a) < 1e-12 * L)
          segs.back().x_end = b, end_force.back() = std::max(0.0, poly(ff, cuts[s + 1]));
        else
          segs.push_back({a, b}), end_force.push_back(std::max(0.0, poly(ff, cuts[s + 1])));
        total += b - a;
        for (int k = 0; k <= degree; ++k) // exact: F is a polynomial on the sub-segment
          force_integral += ff[k] * (std::pow(cuts[s + 1], k + 1) - std::pow(cuts[s], k + 1)) / (k + 1) * dx;
        { // power through the contact: F_N times the stator top's velocity -v_w dw_s/dx (any
          // upper side); into the point layer: the dashpot d_z c_dot^2 and the elastic energy
          // carried across the ends (c_dot = -v_w c')
          const QGauss<1> pq(degree + 2);
          const double    dz_coef = now.damping_scale * d_z_eff;
          for (unsigned int q = 0; q < pq.size(); ++q)
          {
            const double t = cuts[s] + (cuts[s + 1] - cuts[s]) * pq.point(q)[0];
            const double w = (cuts[s + 1] - cuts[s]) * pq.weight(q) * dx, v_sz = -now.v_w * dpoly(cs, t) / dx;
            p_normal += poly(ff, t) * v_sz * w;
            p_damp += dz_coef * v_sz * v_sz * w;
          }
          p_relax += 0.5 * now.v_w * k_z_eff * (std::pow(poly(cc, cuts[s]), 2) - std::pow(poly(cc, cuts[s + 1]), 2));
        }
      }
    }
    stator_top.add_cell(cs, x0, dx); // the lower trace of the contact pairs
    for (int k = 0; k <= 8; ++k)
    {
      const double t = k / 8.0;
      const double c = poly(cc, t), f = poly(ff, t);
      bool active = c > 0 && f > 0;
      result.samples.push_back({{x0 + t * dx, active ? f : 0.0, c, poly(cs, t)}});
    }
  }
  // periodic wrap: a zone through x~ = +-lambda/2
  if (segs.size() > 1 && std::abs(segs.front().x_begin + 0.5 * L) < 1e-12 * L &&
      std::abs(segs.back().x_end - 0.5 * L) < 1e-12 * L)
  {
    segs.front().x_begin = segs.back().x_begin - L;
    segs.pop_back(), end_force.pop_back();
  }
  result.zones = segs;
  result.alpha = total / L;
  result.stator_top_amplitude_m = stator_top.amplitude();
  if (!segs.empty())
  {
    const auto it = std::max_element(segs.begin(), segs.end(), [](auto &a, auto &b) {
      return a.x_end - a.x_begin < b.x_end - b.x_begin;
    });
    const auto main = *it;
    result.b_m = -main.x_begin;
    result.c_m = main.x_end;
    // F_N where the layer enters (x~ = c~, compression zero): the damped point layer's jump to
    // d_z dc/dt (eq. 41), from the cell inside the zone; zero undamped
    result.entry_normal_force_n_m = end_force[it - segs.begin()];
    // stator mid-plane u_z at c~, relative to its mean (App. B: w~_s(c~*))
    for (const auto &cell : mid_cells)
    {
      const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
      if (main.x_end >= x0 && main.x_end <= x0 + dx)
      {
        result.w_s_at_c_m = poly(cell_trace(cell, tr_mid), (main.x_end - x0) / dx) - mean;
        break;
      }
    }
  }
  result.normal_force_integral_n = force_integral;
  // the stator's balance holds for every upper side (the stator has no loss); the layer's
  // split into dashpot and relaxation only for the point layer on a rigid rotor
  result.power.excitation             = excitation_power();
  result.power.stator_to_layer_normal = p_normal;
  if (!upper_mesh())
  {
    result.power.normal_damping    = p_damp;
    result.power.normal_relaxation = p_relax;
  }
}
} // namespace usm::fem::planar
