#include "fedem/de/contact_list.hpp"

#include <algorithm>

namespace fedem::de {

Index ContactList::active_count() const {
  return static_cast<Index>(std::count_if(normal_stiffness.begin(), normal_stiffness.end(),
                                          [](double k) { return k > 0.0; }));
}

void ContactList::clear() { *this = ContactList{}; }

void ContactList::rebuild(std::vector<Index>&& new_a, std::vector<Index>&& new_b) {
  const std::size_t n = new_a.size();
  std::vector<ContactHistory> new_history(n);
  // K_N of the last evaluation travels with the history: the time-step bound taken right
  // after a rebuild reads it, and a nonzero K_N marks the pairs whose history must be cleared
  // if they no longer touch. New pairs were not touching at the last evaluation (the skin
  // guarantees it), so they start at 0.
  std::vector<double> new_stiffness(n, 0.0);
  // Both lists are sorted by (a, b): merge, carrying the state of surviving pairs.
  std::size_t old = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (old < a.size() && (a[old] < new_a[k] || (a[old] == new_a[k] && b[old] < new_b[k]))) ++old;
    if (old < a.size() && a[old] == new_a[k] && b[old] == new_b[k]) {
      new_history[k] = history[old];
      new_stiffness[k] = normal_stiffness[old];
    }
  }
  a = std::move(new_a);
  b = std::move(new_b);
  history = std::move(new_history);
  normal_stiffness = std::move(new_stiffness);
  force.assign(n, Vec3::Zero());
  torque_a.assign(n, Vec3::Zero());
  torque_b.assign(n, Vec3::Zero());
}

void build_rows(const std::vector<Index>& a, Index particle_count, std::vector<Index>& first) {
  first.assign(static_cast<std::size_t>(particle_count) + 1, 0);
  for (Index i : a) ++first[static_cast<std::size_t>(i) + 1];
  for (std::size_t i = 1; i < first.size(); ++i) first[i] += first[i - 1];
}

void ContactAdjacency::build(const ContactList& contacts, Index particle_count) {
  build_rows(contacts.a, particle_count, first);
  b_offset.assign(static_cast<std::size_t>(particle_count) + 1, 0);
  for (Index j : contacts.b) ++b_offset[static_cast<std::size_t>(j) + 1];
  for (std::size_t i = 1; i < b_offset.size(); ++i) b_offset[i] += b_offset[i - 1];
  b_entry.resize(static_cast<std::size_t>(b_offset.back()));
  std::vector<Index> fill(b_offset.begin(), b_offset.end() - 1);
  // Contacts in increasing order: each particle's entries come out sorted by contact index.
  for (Index c = 0; c < contacts.size(); ++c)
    b_entry[static_cast<std::size_t>(fill[static_cast<std::size_t>(contacts.b[static_cast<std::size_t>(c)])]++)] = c;
  b_reach.assign(static_cast<std::size_t>(particle_count) + 1, -1);
  for (std::size_t i = 0; i < static_cast<std::size_t>(particle_count); ++i) {
    Index reach = b_reach[i];
    for (Index c = first[i]; c < first[i + 1]; ++c) reach = std::max(reach, contacts.b[static_cast<std::size_t>(c)]);
    b_reach[i + 1] = reach;
  }
}

}  // namespace fedem::de
