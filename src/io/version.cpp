#include "io/version.hpp"

#ifndef SECTIO_VERSION
#define SECTIO_VERSION "unknown"
#endif

namespace sectio::io {
const char* version() { return SECTIO_VERSION; }
}  // namespace sectio::io
