// Tangential contact of Sec. 3.4: marching from the entry point C (x = c) to the exit B (x = -b)
// along the layer material through stick and slip subzones, eqs. (48)-(57), (63)-(67).
#pragma once

#include <usm/reduced/normal_contact.hpp>

#include <vector>

namespace usm::reduced
{
/// u_c(x) on one subzone: trigonometric polynomial + linear + constant + decaying exponential.
/// Stick: eq. (48). Slip: homogeneous (53) plus particular solution (54), (60) in closed form.
struct ZoneProfile
{
  Eigen::VectorXd trig;     ///< coefficients in the basis (constant entry unused)
  double linear   = 0.0;    ///< coefficient of x
  double constant = 0.0;
  double exp_amplitude = 0.0, exp_rate = 0.0, exp_origin = 0.0;
};

struct Zone
{
  bool   stick;
  int    sign;         ///< sign(v_rel) in slip (F_T = sign mu F_N); 0 in stick
  double upstream;     ///< where the material enters the subzone (larger x)
  double downstream;   ///< where it leaves (smaller x)
  ZoneProfile u;
};

struct TangentialSolution
{
  std::vector<Zone>   zones;             ///< in material order, from c to -b
  std::vector<double> transition_points; ///< p_1 = c, ..., p_{Nc+1} = -b (eq. 57)
  double force_integral = 0.0;           ///< int F_T dx over the zone, one wavelength [N]
  double motor_force_eq45 = 0.0;         ///< n_w int F_T dx (eq. 45): negative when driving
  double motor_force = 0.0;              ///< driving force on the rotor, -n_w int F_T dx [N]
  Eigen::VectorXd projection;            ///< <F_T, phi_j> (coupled mode)
};

class TangentialContactModel
{
public:
  /// The tangential problem at rotor speed v_r, on the given normal contact state.
  TangentialContactModel(const NormalContactModel &normal, const NormalSolution &state, double rotor_speed);

  TangentialSolution solve() const;

  double tangential_force(const TangentialSolution &t, double x) const;
  double layer_displacement(const TangentialSolution &t, double x, int derivative = 0) const;
  /// v_rel = v_s - v_c (eq. 16 with the h-bar sign re-derived: the layer surface lies below the
  /// rotor's neutral axis, its x-displacement is +(h_r/2 + h_c) w_r').
  double relative_velocity(const TangentialSolution &t, double x) const;
  double stator_surface_velocity(double x) const; ///< (h_s/2) v_w w_s'' (eq. 12)
  double layer_surface_velocity(const TangentialSolution &t, double x) const;
  double normal_force(double x) const;
  const Zone *zone_at(const TangentialSolution &t, double x) const;

  double rotor_speed() const { return v_r_; }
  const Derived &derived() const { return d_; }

private:
  ZoneProfile stick_profile(double x0, double u0) const;
  ZoneProfile slip_profile(double x0, double u0, int sign) const;
  double      u_value(const ZoneProfile &p, double x, int derivative) const;
  double      zone_force(const Zone &z, double x) const;
  double      zone_relative_velocity(const Zone &z, double x) const;
  /// Where the zone's indicator turns negative between `from` and -b (or -b).
  double      zone_end(const Zone &z, double from) const;
  double      zone_integral(const Zone &z) const;

  const NormalContactModel &normal_;
  NormalSolution            state_;
  Derived                   d_;
  double                    v_r_, mu_;
  Eigen::VectorXd           fn_;     ///< F_N coefficients
  Eigen::VectorXd           ws_, wr_; ///< w_s, w_r coefficients in the basis
  double                    arm_r_;  ///< h_r/2 + h_c
};
} // namespace usm::reduced
