#pragma once
// The version of sectio (CMake's project version), printed by `sectio --version` and
// written into result.json as "sectio_version".
namespace sectio::io {
const char* version();
}
