// The reduced normal-contact solves: the Winkler start, damped Newton, full contact, the
// admissibility check, and the amplitude and moment problems by continuation from the start.
#include <usm/admissibility.hpp>
#include <usm/derived.hpp>
#include <usm/reduced/normal_contact.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace usm::reduced
{
NormalSolution NormalContactModel::initial_guess(const double amplitude) const
{
  // A sinusoid w cos(k(x - x_c)) on the Winkler layer against a rigid rotor: the elastic half
  // angle theta, and the crest position x_c from the first-harmonic balance in the crest frame,
  //   (lambda/2) S w + P_cos = M L cos(k x_c),  (lambda/2) H w + P_sin = -M L sin(k x_c),
  // where P_sin comes from the layer damping (d_z v_d g') and H from the stator loss.
  const int    N = basis_.harmonics();
  const double k = basis_.wave_number(), lambda = wavelength(), half = 0.5 * lambda;
  NormalSolution s;
  s.A = s.B = s.C = s.D = Eigen::VectorXd::Zero(N);
  const double kappa = d_.p * lambda * k / (2.0 * d_.k_z * amplitude);
  const double theta = winkler_half_angle(std::min(kappa, 0.95 * M_PI)), c = theta / k;
  const double p_cos = d_.k_z * amplitude * (c + std::sin(2 * theta) / (2 * k) - std::cos(theta) * 2 * std::sin(theta) / k);
  const double p_sin = -damping_scale_ * d_.d_z * d_.v_d * amplitude * k * (c - std::sin(2 * theta) / (2 * k));
  const double S1 = scene_.motor.stator.foundation_n_m2 + d_.EI_s * std::pow(k, 4) - d_.rhoA_s * d_.v_w * d_.v_w * k * k;
  const double H1 = scene_.motor.stator.loss_factor / d_.omega_ref * d_.EI_s * d_.v_w * std::pow(k, 5);
  const double X = half * S1 * amplitude + p_cos, Y = half * H1 * amplitude + p_sin;
  const double kxc = std::atan2(-Y, X), xc = kxc / k;
  s.A(0) = amplitude * std::cos(kxc);
  s.B(0) = amplitude * std::sin(kxc);
  s.b    = c - xc;
  s.c    = c + xc;
  s.w_r0 = amplitude * std::cos(theta);
  s.moment_amplitude = std::hypot(X, Y) / load_(TrigBasis::cos_index(1));
  s.frequency_hz    = scene_.operating_point.frequency_hz;
  s.rotor_speed_m_s = scene_.operating_point.rotor_speed_m_s;
  return s;
}

NormalSolution NormalContactModel::newton(Eigen::VectorXd u, const bool amplitude_mode, const double target,
                                          const double moment) const
{
  const int    n       = static_cast<int>(u.size());
  const int    N       = basis_.harmonics();
  const double lambda  = wavelength();
  const double tol     = scene_.reduced ? scene_.reduced->tolerance : 1e-11;
  const int    max_it  = scene_.reduced ? scene_.reduced->max_iterations : 60;
  const double omega   = 2.0 * M_PI * scene_.operating_point.frequency_hz;
  const int    ib = 4 * N + 1, ic = 4 * N + 2;

  Eigen::VectorXd r, r_new, cs(n);
  Eigen::MatrixXd J;
  cs.head(unknowns()) = column_scales();
  if (amplitude_mode)
    cs(n - 1) = d_.k_z * amplitude_scale() * lambda / std::abs(load_(TrigBasis::cos_index(1)));

  auto feasible = [&](const Eigen::VectorXd &v) {
    const double len = v(ib) + v(ic);
    return len > 0.0 && len < lambda && std::abs(v(ib)) < lambda && std::abs(v(ic)) < lambda;
  };
  std::vector<double> history;
  full_residual(u, amplitude_mode, target, moment, omega, r, &J, nullptr);
  for (int it = 0; it <= max_it; ++it)
  {
    const double norm = r.norm();
    history.push_back(norm);
    if (!std::isfinite(norm))
      break;
    if (norm < tol)
    {
      NormalSolution s = unpack(u.head(unknowns()), amplitude_mode ? u(n - 1) : moment);
      s.iterations       = it;
      s.residual_history = history;
      check_admissible(s, amplitude_mode, target);
      return s;
    }
    if (it == max_it)
      break;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(J);
    const Eigen::VectorXd step = -(lu.solve(r));
    if (!step.allFinite())
      break;
    double t = 1.0;
    bool   accepted = false;
    for (int ls = 0; ls < 40; ++ls, t *= 0.5)
    {
      const Eigen::VectorXd trial = u + t * cs.cwiseProduct(step);
      if (!feasible(trial))
        continue;
      full_residual(trial, amplitude_mode, target, moment, omega, r_new, nullptr, nullptr);
      if (r_new.norm() < (1.0 - 1e-4 * t) * norm)
      {
        u        = trial;
        accepted = true;
        break;
      }
    }
    if (!accepted)
      break;
    full_residual(u, amplitude_mode, target, moment, omega, r, &J, nullptr);
  }
  throw NotConverged(fmt::format("normal contact: Newton did not converge after {} iterations "
                                 "(scaled residual {:.3e}, tolerance {:.1e}, contact [{:.4g}, {:.4g}] mm)",
                                 history.size() - 1, history.empty() ? NAN : history.back(), tol,
                                 -u(ib) * 1e3, u(ic) * 1e3),
                     history);
}

NormalSolution NormalContactModel::solve_full_contact(const bool amplitude_mode, const double target,
                                                      const double moment) const
{
  // Contact over the whole wavelength: F_N = k_z g + d_z v_d g' everywhere; the problem is linear.
  const int    N = basis_.harmonics();
  const int    n = 4 * N + 1;
  const double lambda = wavelength(), half = 0.5 * lambda;
  const double v_w = d_.v_w, v_d = d_.v_d, dz = damping_scale_ * d_.d_z, kz = d_.k_z;
  const double hs = scene_.motor.stator.height_m, hr = scene_.motor.rotor.height_m;
  const Eigen::MatrixXd Q = basis_.gram(-half, half);
  const Eigen::MatrixXd W = kz * Q + dz * v_d * Q * basis_.derivative_matrix();
  const Eigen::VectorXd Dt = basis_.derivative_matrix().transpose() * tangential_projection_;
  const Eigen::MatrixXd G = gap_map(n);
  const Eigen::MatrixXd WG = W * G;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd f_moment = Eigen::VectorXd::Zero(n), f_rest = Eigen::VectorXd::Zero(n);
  const bool rigid = scene_.motor.rotor.rigid;
  add_harmonic_rows(K, WG, v_w, v_d);
  for (int i = 1; i <= N; ++i)
  {
    const int jc = TrigBasis::cos_index(i), js = TrigBasis::sin_index(i);
    f_moment(i - 1) = load_(jc);
    f_moment(N + i - 1) = load_(js);
    f_rest(i - 1) = 0.5 * hs * Dt(jc);
    f_rest(N + i - 1) = 0.5 * hs * Dt(js);
    if (!rigid)
    {
      f_rest(2 * N + i - 1) = 0.5 * hr * Dt(jc);
      f_rest(3 * N + i - 1) = 0.5 * hr * Dt(js);
    }
  }
  K.row(4 * N) = WG.row(0);
  f_rest(4 * N) = d_.p * lambda;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
  const Eigen::VectorXd x_m = lu.solve(f_moment), x_r = lu.solve(f_rest);
  double M = moment;
  if (amplitude_mode)
  {
    // amplitude = |M x_m + x_r| in the first harmonic: a quadratic in M; the root with M of the
    // sign that puts the crest at x = 0 for positive stiffness is the larger one.
    const double a2 = x_m(0) * x_m(0) + x_m(N) * x_m(N);
    const double a1 = 2.0 * (x_m(0) * x_r(0) + x_m(N) * x_r(N));
    const double a0 = x_r(0) * x_r(0) + x_r(N) * x_r(N) - target * target;
    const double disc = a1 * a1 - 4 * a2 * a0;
    if (a2 <= 0 || disc < 0)
      throw NotConverged("full contact: the target amplitude cannot be reached", {});
    const double r1 = (-a1 + std::sqrt(disc)) / (2 * a2), r2 = (-a1 - std::sqrt(disc)) / (2 * a2);
    M = (r1 * x_m(0) + x_r(0) >= 0) ? r1 : r2;
  }
  const Eigen::VectorXd x = M * x_m + x_r;
  NormalSolution s;
  s.A = x.segment(0, N);
  s.B = x.segment(N, N);
  s.C = x.segment(2 * N, N);
  s.D = x.segment(3 * N, N);
  s.w_r0 = x(4 * N);
  s.b = s.c = half;
  s.full_contact = true;
  s.moment_amplitude = M;
  s.frequency_hz = scene_.operating_point.frequency_hz;
  s.rotor_speed_m_s = scene_.operating_point.rotor_speed_m_s;
  check_admissible(s, amplitude_mode, target);
  return s;
}

void NormalContactModel::check_admissible(const NormalSolution &s, const bool amplitude_mode, const double target) const
{
  // A small residual is not enough at extreme scene values: the target amplitude must be met, the
  // layer not be compressed through its height and the stator strain stay in linear theory.
  AdmissibilityCheck check(scene_.checks);
  if (amplitude_mode)
    check.amplitude(s.stator_amplitude(), target);
  const double lambda = wavelength(), len = s.full_contact ? lambda : s.b + s.c;
  const double from = s.full_contact ? -0.5 * lambda : -s.b;
  const Eigen::VectorXd g = gap_coefficients(s);
  const int samples = 8 * basis_.harmonics() + 32;
  Eigen::VectorXd phi;
  double compression = 0, deflection = 0;
  for (int i = 0; i <= samples; ++i)
  {
    basis_.values(from + len * i / samples, phi);
    compression = std::max(compression, g.dot(phi));
    deflection  = std::max(deflection, std::abs(stator(s, -0.5 * lambda + lambda * i / samples)));
  }
  check.layer_compression(compression, scene_.motor.layer.height_m);
  check.bending_strain(deflection, basis_.wave_number(), scene_.motor.stator.height_m);
  check.finite("moment amplitude", s.moment_amplitude);
  if (!check.ok()) // as a non-convergence, so that every continuation and retry treats it as one
    throw NotConverged(check.message("normal contact"), s.residual_history);
}

NormalSolution NormalContactModel::solve_for_amplitude(const double amplitude, const NormalSolution *guess) const
{
  if (!(amplitude > 0))
    throw std::invalid_argument("solve_for_amplitude: amplitude must be positive");
  const_cast<NormalContactModel *>(this)->amplitude_hint_ = amplitude;
  const double lambda = wavelength(), k = basis_.wave_number();
  const double kappa  = d_.p * lambda * k / (2.0 * d_.k_z * amplitude);

  // Full contact where the stator amplitude is small against the static layer compression.
  auto try_full = [&]() -> std::optional<NormalSolution> {
    try
    {
      NormalSolution f = solve_full_contact(true, amplitude, 0.0);
      if (consistency_violation(f) < 1e-9)
        return f;
    }
    catch (const NotConverged &)
    {}
    return std::nullopt;
  };
  if ((guess && guess->full_contact) || (!guess && kappa >= M_PI))
    if (auto f = try_full())
      return *f;

  NormalSolution start = (guess && !guess->full_contact) ? *guess : initial_guess(amplitude);
  auto run = [&](const NormalSolution &g) {
    Eigen::VectorXd u(unknowns() + 1);
    u << pack(g), g.moment_amplitude;
    NormalSolution s = newton(u, true, amplitude, 0.0);
    return s;
  };
  try
  {
    return run(start);
  }
  catch (const NotConverged &first)
  {
    if (auto f = try_full())
      return *f;
    // Sec. 3.3: solve the elastic problem (symmetric) first, then increase d_z step by step.
    const double full_scale = damping_scale_;
    auto *self = const_cast<NormalContactModel *>(this);
    NormalSolution current = initial_guess(amplitude);
    double reached = 0.0, step = 0.25 * full_scale;
    try
    {
      self->damping_scale_ = 0.0;
      current = run(current);
      while (reached < full_scale && step > 1e-4 * std::max(full_scale, 1e-300))
      {
        const double next = std::min(full_scale, reached + step);
        self->damping_scale_ = next;
        try
        {
          current = run(current);
          reached = next;
          step *= 1.5;
        }
        catch (const NotConverged &)
        {
          step *= 0.5;
        }
      }
    }
    catch (const NotConverged &)
    {
    }
    self->damping_scale_ = full_scale;
    if (reached >= full_scale && full_scale > 0)
      return current;
    throw first;
  }
}

NormalSolution NormalContactModel::solve_for_moment(const double moment, const NormalSolution *guess) const
{
  const double lambda = wavelength(), k = basis_.wave_number(), half = 0.5 * lambda;
  auto run = [&](const NormalSolution &g) {
    return newton(pack(g), false, 0.0, moment);
  };
  if (guess)
  {
    if (guess->full_contact)
    {
      NormalSolution f = solve_full_contact(false, 0.0, moment);
      if (consistency_violation(f) < 1e-9)
        return f;
    }
    else
      return run(*guess);
  }
  // Start: the first-harmonic balance of an imposed sinusoid on the elastic Winkler layer,
  // r(w) = (lambda/2) S_1 w + P_1(w) - M_hat <M'', cos kx>; the root of largest amplitude (the
  // resonant branch) is taken. Several roots mean several steady states (the jump of Fig. 5).
  const double S1 = scene_.motor.stator.foundation_n_m2 + d_.EI_s * std::pow(k, 4) - d_.rhoA_s * d_.v_w * d_.v_w * k * k;
  auto residual_1 = [&](const double w) {
    const double a = std::abs(w);
    const double kappa = d_.p * lambda * k / (2.0 * d_.k_z * a);
    double P1;
    if (kappa >= M_PI)
      P1 = d_.k_z * w * half;
    else
    {
      const double th = winkler_half_angle(kappa), c = th / k;
      P1 = d_.k_z * w * (c + std::sin(2 * th) / (2 * k) - std::cos(th) * 2 * std::sin(th) / k);
    }
    return half * S1 * w + P1 - moment * load_(TrigBasis::cos_index(1));
  };
  const double a0 = std::max(d_.static_compression, 1e-12);
  double best = 0.0;
  int    roots = 0;
  for (const double sign : {1.0, -1.0})
  {
    double prev_w = sign * a0 * 1e-3, prev_r = residual_1(prev_w);
    for (int i = 1; i <= 400; ++i)
    {
      const double w = sign * a0 * 1e-3 * std::pow(10.0, 7.0 * i / 400.0), rr = residual_1(w);
      if ((rr > 0) != (prev_r > 0))
      {
        double lo = prev_w, hi = w, rlo = prev_r;
        for (int j = 0; j < 100; ++j)
        {
          const double mid = 0.5 * (lo + hi), rm = residual_1(mid);
          ((rm > 0) == (rlo > 0) ? lo : hi) = mid;
          if ((rm > 0) == (rlo > 0))
            rlo = rm;
        }
        ++roots;
        if (std::abs(lo) > std::abs(best))
          best = lo;
      }
      prev_w = w;
      prev_r = rr;
    }
  }
  if (best == 0.0)
    throw NotConverged(fmt::format("normal contact: no steady state found for M_hat = {:.6g} N m", moment), {});
  NormalSolution s = solve_for_amplitude(std::abs(best));
  s.candidate_states = roots;
  if ((s.moment_amplitude > 0) != (moment > 0))
  {
    // shift by half a wavelength: M(x + lambda/2) = -M(x), so the same contact state at -M_hat
    for (int n = 1; n <= basis_.harmonics(); n += 2)
    {
      s.A(n - 1) = -s.A(n - 1);
      s.B(n - 1) = -s.B(n - 1);
      s.C(n - 1) = -s.C(n - 1);
      s.D(n - 1) = -s.D(n - 1);
    }
    s.b -= half;
    s.c += half;
    s.moment_amplitude = -s.moment_amplitude;
  }
  if (s.full_contact)
  {
    NormalSolution f = solve_full_contact(false, 0.0, moment);
    if (consistency_violation(f) < 1e-9)
      return f;
    throw NotConverged("normal contact: full contact state is not consistent", {});
  }
  NormalSolution result = run(s);
  result.candidate_states = roots;
  return result;
}

NormalSolution NormalContactModel::solve() const
{
  const OperatingPoint &op = scene_.operating_point;
  return op.stator_amplitude_m ? solve_for_amplitude(*op.stator_amplitude_m) : solve_for_moment(*op.moment_amplitude_n);
}
} // namespace usm::reduced
