// The overlay plots of a scene's run (harness_rooms.h): the reduced and the FE model on one
// figure where both ran (normal force, resonance at fixed M^, speed-force), PNG files in the
// scene's output folder.
#include "harness_rooms.h"
#include <usm/reduced/studies.hpp>

#include <fmt/format.h>

namespace usm::compare::rooms
{
using nlohmann::json;

void write_overlay_plots(const SceneRunState &st)
{
  const json  &r      = st.reduced;
  const double lambda = st.scene.motor.wavelength_m;
  // F_N overlay
  if (st.scene.reduced && !st.fem_samples.rows.empty())
  {
    reduced::NormalContactModel   m(st.scene, st.scene.reduced->harmonics);
    const reduced::NormalSolution s = m.solve();
    Table t({"x_m", "normal_force_n_m"});
    for (int i = 0; i <= 800; ++i)
    {
      const double x = lambda * (i / 800.0 - 0.5);
      t.add({x, m.normal_force(s, x)});
    }
    const double ps = derive(st.scene).pressure_scale;
    write_plot(st.o.out_dir + "/normal_force_overlay.png",
               {"Normal contact force: reduced vs FE", "x / lambda", "F_N / [p]",
                {{&t, "x_m", "normal_force_n_m", "reduced (beam + point layer)", 1 / lambda, 1 / ps},
                 {&st.fem_samples, "x_m", "normal_force_n_m", "FE (2D stator)", 1 / lambda, 1 / ps}},
                ""});
  }
  if (!st.fem_resonance.empty())
  {
    Table red({"frequency_hz", "stator_amplitude_m"});
    if (r.contains("resonance") && r["resonance"].contains("points"))
      for (const auto &p : r["resonance"]["points"])
        red.add({p["frequency_hz"].get<double>(), p["stator_amplitude_m"].get<double>()});
    Plot pl{"Resonance at fixed M^: reduced vs FE", "f [kHz]", "first-harmonic stator amplitude [um]", {},
            fmt::format("set yrange [0:{:g}]", 5e6 * st.scene.operating_point.stator_amplitude_m.value_or(2e-6))};
    if (!red.rows.empty())
      pl.curves.push_back({&red, "frequency_hz", "stator_amplitude_m", "reduced (all traces)", 1e-3, 1e6, "points"});
    const char *names[] = {"FE, from the operating point (down)", "FE, from the operating point (up)",
                           "FE, sweep up from f_min", "FE, sweep down from f_max"};
    for (std::size_t i = 0; i < st.fem_resonance.size() && i < 4; ++i)
      pl.curves.push_back({&st.fem_resonance[i], "frequency_hz", "stator_amplitude_m", names[i], 1e-3, 1e6});
    write_plot(st.o.out_dir + "/resonance_overlay.png", pl);
  }
  if (!st.fem_speed_force.rows.empty() && r.contains("speed_force") && r["speed_force"].contains("points"))
  {
    Table red({"rotor_speed_m_s", "motor_force_n"}); // the reduced model's curve of this run
    for (const auto &p : r["speed_force"]["points"])
      red.add({p["rotor_speed_m_s"].get<double>(), p["motor_force_n"].get<double>()});
    write_plot(st.o.out_dir + "/speed_force_overlay.png",
               {"Speed-force curve: reduced vs FE", "rotor speed v_r [m/s]", "motor force [N]",
                {{&red, "rotor_speed_m_s", "motor_force_n", "reduced (beam, decoupled)"},
                 {&st.fem_speed_force, "rotor_speed_m_s", "motor_force_n", "FE (2D stator, F_T fed back)", 1.0, 1.0,
                  "linespoints"}},
                ""});
  }
}
} // namespace usm::compare::rooms
