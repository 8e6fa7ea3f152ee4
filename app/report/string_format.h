// printf-style formatting onto the end of a string, for the report files and tables that are
// built line by line (Table I, timeline.svg, `conchrc bench`'s table).
#ifndef CONCHRC_APP_REPORT_STRING_FORMAT_H_
#define CONCHRC_APP_REPORT_STRING_FORMAT_H_

#include <string>

namespace conchrc::report {

// Appends `format` filled in as std::printf would to `out`, however long the result.
__attribute__((format(printf, 2, 3))) void Appendf(std::string* out, const char* format, ...);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_STRING_FORMAT_H_
