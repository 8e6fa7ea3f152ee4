// The message ParseCellConfig gives for a cell file's text (named cell.yaml), or "" if it loads.
#ifndef CONCHRC_TESTS_TWIN_CELL_CONFIG_ERROR_H_
#define CONCHRC_TESTS_TWIN_CELL_CONFIG_ERROR_H_

#include <string>

#include "twin/cell_config.h"

namespace conchrc::twin::testing {

inline std::string CellConfigErrorOf(const std::string& yaml) {
  try {
    ParseCellConfig(yaml, "cell.yaml", "");
  } catch (const CellConfigError& error) {
    return error.what();
  }
  return "";
}

}  // namespace conchrc::twin::testing

#endif  // CONCHRC_TESTS_TWIN_CELL_CONFIG_ERROR_H_
