// The PostgreSQL backend of a build without it (TROCAR_WITH_POSTGRESQL=OFF): a server target is
// recognised and refused with the option to turn on, rather than taken for a file name.
#include "store_backend.h"

namespace trocar::metrics::detail {

Result<std::unique_ptr<StoreBackend>> open_postgres(const std::string&, const std::string& shown,
                                                    Store::Mode) {
  return make_error(
      shown,
      "this trocar was built without PostgreSQL (configure with -DTROCAR_WITH_POSTGRESQL=ON "
      "and libpq-dev installed)");
}

}  // namespace trocar::metrics::detail
