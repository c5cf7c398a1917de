#pragma once
/// A folder of settled deposit beds shared between runs (fedem-run --deposit-cache DIR). Raining
/// a deposit costs most of a footing case's set-up, and the footing cases N = 0, 1, 2 rain the
/// same first layers (the layers under a grid are those of the undivided deposit, same seeds):
/// with a cache the first of them to rain a layer stores the bed, and the others start from it.
///
/// The bed of key K (scene::deposit_bed_key) after k layers is the file
/// `deposit-<64-bit FNV-1a of K, hex>-layout<L>-<k>.h5` (L = kStateFileLayout: a bed of another
/// file layout is not found); it holds K itself, which a lookup compares, so that a hash
/// collision cannot reuse another deposit's bed. A bed is never replaced. The key names
/// the fedem version: after changing the DE code without changing the version, empty the folder.
#include <filesystem>
#include <optional>
#include <string>

#include "fedem/io/checkpoint.hpp"
#include "fedem/scene/sample_preparation.hpp"

namespace fedem::io {

class DepositCache {
 public:
  /// Creates the folder if needed. Throws InputError if it cannot.
  explicit DepositCache(std::filesystem::path folder);

  /// The stored bed of `key` with the most layers, at most `max_layers`; none if there is none.
  [[nodiscard]] std::optional<scene::DepositProgress> find(const std::string& key, int max_layers) const;
  /// Store the bed (`bed.layers_done` layers) unless one of that key and depth is there.
  void store(const std::string& key, const scene::DepositProgress& bed) const;
  /// The file of the bed of `key` after `layers` layers.
  [[nodiscard]] std::filesystem::path file(const std::string& key, int layers) const;

 private:
  std::filesystem::path folder_;
};

}  // namespace fedem::io
