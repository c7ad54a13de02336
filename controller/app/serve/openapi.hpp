// The OpenAPI 3.1 description of `hestia serve`'s API: the text of
// controller/app/serve/openapi.json, embedded at build time (CMake writes
// it into a generated source), served as GET /api/v1/openapi.json.
// A test checks it against the routes the server registers and the
// answers it gives (tests/controller/serve_openapi_test.py).
#pragma once

namespace hestia::controller::serve {

// The JSON text, as the file has it; static storage.
const char* openapi_text();

}  // namespace hestia::controller::serve
