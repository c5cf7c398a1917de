#include "fedem/io/deposit_cache.hpp"

#include <cstdint>
#include <cstdio>
#include <system_error>

#include "fedem/core/error.hpp"
#include "fedem/io/checkpoint.hpp"

namespace fedem::io {
namespace {

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

DepositCache::DepositCache(std::filesystem::path folder) : folder_(std::move(folder)) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec || !std::filesystem::is_directory(folder_))
    throw InputError(folder_.string() + ": cannot use this folder as the deposit cache (" + ec.message() + ")");
}

std::filesystem::path DepositCache::file(const std::string& key, int layers) const {
  // Beds of another file layout are not found (they stay for the fedem that wrote them).
  return folder_ / ("deposit-" + fnv1a_hex(key) + "-layout" + std::to_string(kStateFileLayout) + "-" +
                    std::to_string(layers) + ".h5");
}

std::optional<scene::DepositProgress> DepositCache::find(const std::string& key, int max_layers) const {
  for (int k = max_layers; k > 0; --k)
    if (std::filesystem::exists(file(key, k))) return read_deposit_bed(file(key, k).string(), key);
  return std::nullopt;
}

void DepositCache::store(const std::string& key, const scene::DepositProgress& bed) const {
  const std::filesystem::path f = file(key, bed.layers_done);
  if (!std::filesystem::exists(f)) write_deposit_bed(f.string(), key, bed);
}

}  // namespace fedem::io
