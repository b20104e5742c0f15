#include "api/version.hpp"

#include "cbtreq_version.h"

namespace cbt::api {

std::string_view version() { return CBTREQ_VERSION; }
std::string_view git_commit() { return CBTREQ_GIT_COMMIT; }

}  // namespace cbt::api
