#pragma once
// The options of `stickslip table` as given (lists of words and numbers), turned into the grid the
// table is computed on: one function for the command line and the Python module, so both refuse
// the same inputs with the same words.
#include <string>
#include <vector>

#include "collision/tables/table.hpp"

namespace stickslip::app {

struct TableRequest {
  collision::TableGrid grid;    // kappa, mu, e_n, angles_deg and the numeric settings as given
  bool paper = false;           // the paper's grid for every list not given
  bool contacts_given = false;  // with `paper`: the contacts default to pair and wall unless given
  std::vector<std::string> rules{"overlap"}, contacts{"pair"};
  std::string integrator = "reference", distribution = "flux";
  std::vector<double> angle_range;  // empty, or start stop step (degrees) in place of the angles
};

// The grid; throws ParameterError naming the first bad option (the grid itself is validated by
// collision::compute_table).
collision::TableGrid grid_of(const TableRequest& r);

}  // namespace stickslip::app
