// Dataset caching: the SHA-256 key of a spec (source file bytes + spec + format
// version), where caches live (argument, else $SAGE_CACHE_DIR, else
// .cache/sage), and load-or-build.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sage_core/data/dataset_spec.h"
#include "sage_core/data/phase_time.h"
#include "sage_core/data/window.h"

namespace sage {

// SHA-256 over the format version, CanonicalSpec(spec) and, for every file of
// ListDatasetFiles in order, its relative path and the SHA-256 of its bytes.
std::string DatasetCacheKey(const DatasetSpec& spec, const std::string& data_root);

// `explicit_dir` if not empty, else $SAGE_CACHE_DIR if set and not empty, else
// ".cache/sage".
std::string ResolveCacheDir(const std::string& explicit_dir);

// <cache_dir>/<family>-<scene or protocol>-<split>-<key>.sagewin
std::string DatasetCachePath(const DatasetSpec& spec, const std::string& key,
                             const std::string& cache_dir);

struct LoadedDataset {
  std::vector<SceneWindow> windows;
  std::string key;
  std::string cache_path;
  bool from_cache = false;  // true: loaded; false: built (and the cache written)
  std::string warning;      // one line when a corrupt or stale cache was replaced
  PhaseTime hash;           // computing the key (reading the source files' bytes)
  PhaseTime load;           // reading the cache (whether or not it was usable)
  PhaseTime build;          // parsing and windowing, when built
  PhaseTime write;          // writing the cache, when built
};

struct CacheOptions {
  std::string cache_dir;             // resolved with ResolveCacheDir
  bool force_rebuild = false;        // ignore an existing cache and write a fresh one
  std::ostream* warnings = nullptr;  // where the one-line warning goes (besides the result)
};

// Returns the cached windows when a cache with the spec's key is intact,
// otherwise builds the dataset and writes the cache (creating the directory). A
// corrupt cache is rebuilt with a warning, never trusted. Throws DataError for
// bad input data or an unwritable cache.
LoadedDataset LoadOrBuildDataset(const DatasetSpec& spec, const std::string& data_root,
                                 const CacheOptions& options);

}  // namespace sage
