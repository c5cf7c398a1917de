#pragma once
/// Persistent contact lists (STYLE §6, §7). Each entry is a candidate pair found by the
/// neighbour search within the Verlet skin; it carries its history across steps and across
/// rebuilds (merged by pair key), and writes its output into its own slot so the per-particle
/// sum can run race-free in a fixed order.
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/de/contact_law.hpp"

namespace fedem::de {

struct ContactList {
  // Per contact: the pair, sorted by (a, b) after every rebuild.
  std::vector<Index> a;                  ///< particle index (sphere A)
  std::vector<Index> b;                  ///< particle index (sphere B) or wall index
  std::vector<ContactHistory> history;   ///< per contact, carried across steps and rebuilds
  // Per contact outputs of the current step (zero when not touching).
  std::vector<Vec3> force;               ///< force on A [N]
  std::vector<Vec3> torque_a;            ///< moment on A about its centre [N m]
  std::vector<Vec3> torque_b;            ///< moment on B about its centre [N m]
  std::vector<double> normal_stiffness;  ///< K_N of the contact, 0 when not touching [N/m]

  [[nodiscard]] Index size() const { return static_cast<Index>(a.size()); }
  /// Number of pairs actually touching (K_N > 0) at the last force evaluation.
  [[nodiscard]] Index active_count() const;
  void clear();

  /// Replace the pairs by `new_a`/`new_b` (sorted by (a, b)), keeping the history and the
  /// normal stiffness of pairs present in both (a linear merge of two sorted lists); forces and
  /// torques restart at zero.
  void rebuild(std::vector<Index>&& new_a, std::vector<Index>&& new_b);

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("a", &ContactList::a);
    f("b", &ContactList::b);
    f("history", &ContactList::history);
    f("force", &ContactList::force);
    f("torque_a", &ContactList::torque_a);
    f("torque_b", &ContactList::torque_b);
    f("normal_stiffness", &ContactList::normal_stiffness);
  }
};
static_assert(lists_every_member<ContactList>());

/// Contacts sorted by (a, b) make the contacts in which particle i is A the contiguous range
/// [first[i], first[i + 1]): fill `first` (size particle_count + 1) from the sorted `a`.
void build_rows(const std::vector<Index>& a, Index particle_count, std::vector<Index>& first);

/// For each particle, the contacts that touch it (CSR), so per-particle work runs in a fixed
/// order: as A, the contiguous row [first[i], first[i + 1]); as B, the contacts
/// b_entry[b_offset[i] .. b_offset[i + 1]), in increasing contact order.
struct ContactAdjacency {
  std::vector<Index> first;     ///< size particles + 1
  std::vector<Index> b_offset;  ///< size particles + 1
  std::vector<Index> b_entry;   ///< contact indices
  /// Size particles + 1: the largest B among the contacts of rows < i (−1 if none). Particles
  /// above b_reach[i] are touched by no contact before row i (the fused step's thread split).
  std::vector<Index> b_reach;

  void build(const ContactList& contacts, Index particle_count);
};

}  // namespace fedem::de
