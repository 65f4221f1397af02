// Loads flocksim_cmaes.so, the CMA-ES module of `flocksim tune` (batch/cmaes.hpp).
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

#include "batch/cmaes.hpp"
#include "flocksim/data_paths.hpp"

#ifndef FLOCKSIM_INSTALLED_CMAES_DIR
#error "FLOCKSIM_INSTALLED_CMAES_DIR (the module's directory relative to the installed bin directory) must be defined by the build"
#endif

namespace flocksim {

namespace {

// The module beside the executable (a build tree, where CMake puts both in the
// same directory), then the installed one (lib/flocksim/, relative to bin/).
// Loaded once and never unloaded: pagmo's registrations must stay valid.
CmaesCreate load_module() {
  static std::once_flag once;
  static CmaesCreate create = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    const std::filesystem::path dir = executable_dir();
    std::string tried;
    for (const std::filesystem::path& path :
         {dir / kCmaesModuleName, (dir / FLOCKSIM_INSTALLED_CMAES_DIR / kCmaesModuleName).lexically_normal()}) {
      std::error_code ec;
      if (dir.empty() || !std::filesystem::exists(path, ec)) {
        tried += (tried.empty() ? "" : ", ") + path.string() + " (absent)";
        continue;
      }
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        const char* why = dlerror();
        tried += (tried.empty() ? "" : ", ") + path.string() + " (" + (why ? why : "dlopen failed") + ")";
        continue;
      }
      if (void* symbol = dlsym(handle, kCmaesCreateSymbol)) {
        create = reinterpret_cast<CmaesCreate>(symbol);
        return;
      }
      tried += (tried.empty() ? "" : ", ") + path.string() + " (no " + kCmaesCreateSymbol + ")";
    }
    failure = "flocksim tune: cannot load its CMA-ES module " + std::string(kCmaesModuleName) + ": tried " + tried;
  });
  if (create == nullptr) throw std::runtime_error(failure);
  return create;
}

}  // namespace

void load_cmaes_module() { (void)load_module(); }

std::unique_ptr<CmaesSearch> make_cmaes_search(CmaesOracle& oracle, std::size_t dim,
                                               const std::vector<std::vector<double>>& initial,
                                               unsigned population_seed, unsigned algorithm_seed) {
  return std::unique_ptr<CmaesSearch>(load_module()(&oracle, dim, &initial, population_seed, algorithm_seed));
}

}  // namespace flocksim
