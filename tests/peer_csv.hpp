// The peers' recordings (tests/data/peers/): CSV text with a header line, read
// as columns of numbers by name; an empty cell is NaN (a value the peer did not
// record at that time), and so is a missing one at the end of a row.
#pragma once

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace flocksim::test_util {

inline std::map<std::string, std::vector<double>> csv_columns(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    std::string name;
    while (std::getline(h, name, ',')) names.push_back(name);
  }
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string cell;
    // A row short of cells (a trailing empty one included) is padded with NaN, so
    // that every column keeps one value per row.
    for (std::size_t c = 0; c < names.size(); ++c) {
      const bool read = static_cast<bool>(std::getline(r, cell, ','));
      cols[names[c]].push_back(!read || cell.empty() ? std::nan("") : std::stod(cell));
    }
  }
  return cols;
}

}  // namespace flocksim::test_util
