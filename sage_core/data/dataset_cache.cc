#include "sage_core/data/dataset_cache.h"

#include <cstdlib>
#include <filesystem>

#include "common/hash.h"
#include "sage_core/data/data_error.h"
#include "sage_core/data/dataset.h"
#include "sage_core/data/window_cache.h"

namespace sage {
namespace {

namespace fs = std::filesystem;

std::string HashSourceFile(const std::string& data_root, const std::string& relative) {
  const std::string path = (fs::path(data_root) / relative).string();
  try {
    return Sha256File(path);
  } catch (const std::runtime_error& e) {
    throw DataError(e.what());
  }
}

}  // namespace

std::string DatasetCacheKey(const DatasetSpec& spec, const std::string& data_root) {
  const DatasetFiles files = ListDatasetFiles(spec, data_root);
  std::string material = "sage-window-cache v" + std::to_string(kWindowCacheFormatVersion) + "\n" +
                         CanonicalSpec(spec) + "\n";
  for (const std::vector<std::string>* list : {&files.recordings, &files.auxiliary}) {
    for (const std::string& file : *list) {
      material += file + " " + HashSourceFile(data_root, file) + "\n";
    }
  }
  return Sha256Hex(material);
}

std::string ResolveCacheDir(const std::string& explicit_dir) {
  if (!explicit_dir.empty()) return explicit_dir;
  const char* env = std::getenv("SAGE_CACHE_DIR");
  if (env != nullptr && env[0] != '\0') return env;
  return ".cache/sage";
}

std::string DatasetCachePath(const DatasetSpec& spec, const std::string& key,
                             const std::string& cache_dir) {
  const std::string middle = spec.family == DatasetFamily::kEthUcy
                                 ? "eth_ucy-" + spec.scene
                                 : "sdd-" + std::string(SddProtocolName(spec.protocol));
  return (fs::path(cache_dir) / (middle + "-" + spec.split + "-" + key + ".sagewin")).string();
}

LoadedDataset LoadOrBuildDataset(const DatasetSpec& spec, const std::string& data_root,
                                 const CacheOptions& options) {
  LoadedDataset result;
  const std::string cache_dir = ResolveCacheDir(options.cache_dir);
  const Stopwatch hash_watch;
  result.key = DatasetCacheKey(spec, data_root);
  result.hash = hash_watch.Elapsed();
  result.cache_path = DatasetCachePath(spec, result.key, cache_dir);

  if (!options.force_rebuild) {
    const Stopwatch load_watch;
    CacheReadResult cached = ReadWindowCache(result.cache_path, result.key);
    result.load = load_watch.Elapsed();
    if (cached.status == CacheReadResult::Status::kLoaded) {
      result.windows = std::move(cached.windows);
      result.from_cache = true;
      return result;
    }
    if (cached.status != CacheReadResult::Status::kMissing) {
      result.warning = "warning: rebuilding the window cache: " + cached.problem;
      if (options.warnings != nullptr) *options.warnings << result.warning << std::endl;
    }
  }

  const Stopwatch build_watch;
  result.windows = BuildDataset(spec, data_root, options.warnings);
  result.build = build_watch.Elapsed();

  const Stopwatch write_watch;
  std::error_code error;
  fs::create_directories(cache_dir, error);
  if (error) throw DataError(cache_dir + ": cannot create the cache directory: " + error.message());
  WriteWindowCache(result.cache_path, result.key, result.windows);
  result.write = write_watch.Elapsed();
  return result;
}

}  // namespace sage
