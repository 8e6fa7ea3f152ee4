#include "app/report/string_format.h"

#include <cstdarg>
#include <cstdio>

namespace conchrc::report {

void Appendf(std::string* out, const char* format, ...) {
  va_list arguments;
  va_start(arguments, format);
  va_list again;
  va_copy(again, arguments);
  const int size = std::vsnprintf(nullptr, 0, format, arguments);
  va_end(arguments);
  if (size > 0) {
    // vsnprintf writes the terminating NUL too: one more byte, then cut it off
    const std::size_t end = out->size();
    out->resize(end + static_cast<std::size_t>(size) + 1);
    std::vsnprintf(out->data() + end, static_cast<std::size_t>(size) + 1, format, again);
    out->resize(end + static_cast<std::size_t>(size));
  }
  va_end(again);
}

}  // namespace conchrc::report
