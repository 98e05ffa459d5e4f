// Output (fem/planar): the displacement and the material ids as VTU.
#include "planar_model.h"

#include <usm/results.hpp>

#include <deal.II/numerics/data_out.h>

#include <sstream>

namespace usm::fem::planar
{
void PlanarModel::output_results() const
{
  if (opts.vtu_file.empty() || !is_writer())
    return;
  Vector<double> u(n_dofs);
  for (types::global_dof_index i = 0; i < n_dofs; ++i)
    u(i) = solution(i);
  Vector<float> material(triangulation.n_active_cells());
  for (const auto &cell : triangulation.active_cell_iterators())
    material(cell->active_cell_index()) = cell->material_id();
  DataOut<2> data_out;
  data_out.attach_dof_handler(dof_handler);
  std::vector<DataComponentInterpretation::DataComponentInterpretation> interp(
    2, DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(u, std::vector<std::string>(2, "displacement"), DataOut<2>::type_dof_data, interp);
  data_out.add_data_vector(material, "material");
  data_out.build_patches(degree);
  // through write_atomically: no .tmp left on failure, and a study that fails after this solve
  // takes the VTU back with its other files (discard_outputs_since)
  std::ostringstream out;
  data_out.write_vtu(out);
  write_atomically(opts.vtu_file, out.str());
}
} // namespace usm::fem::planar
