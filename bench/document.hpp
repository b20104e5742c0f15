// A Model written as a request document (docs/input-format.md, "Input format"), for cbtreq_gen and the
// parse benchmark: the same bytes a client would POST.
#pragma once

#include <string>

#include "core/model/model.hpp"

namespace cbt::bench {

// The document of `m`, compact (no whitespace); every node type, count and threshold.
std::string request_document(const Model& m);

}  // namespace cbt::bench
