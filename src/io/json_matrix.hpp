// Internal to the io writers (not installed): a matrix as JSON, a list of rows.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace kanedyn::io::detail {

inline nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace kanedyn::io::detail
