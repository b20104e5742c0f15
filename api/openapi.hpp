// The OpenAPI 3.1 document of every route, and the JSON Schema of a CBT document.
#pragma once

#include <string>

namespace cbt::api {

const std::string& openapi_document();  // served at GET /openapi.json
const std::string& cbt_schema();        // JSON Schema (2020-12) of a request body

}  // namespace cbt::api
