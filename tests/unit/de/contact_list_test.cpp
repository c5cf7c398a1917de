#include "fedem/de/contact_list.hpp"

#include <gtest/gtest.h>

#include <vector>

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

/// A history that identifies its pair (a, b).
ContactHistory tagged(Index a, Index b) {
  ContactHistory h;
  h.shear_force = Vec3(a, b, 1.0);
  h.rolling_angle = Vec3(0.0, a + 0.5, b + 0.5);
  h.normal = Vec3::UnitX();
  return h;
}

}  // namespace

TEST(ContactList, RebuildKeepsTheHistoryOfSurvivingPairs) {
  ContactList list;
  list.rebuild({0, 0, 1, 2, 5}, {1, 3, 2, 7, 6});
  for (Index c = 0; c < list.size(); ++c) list.history[static_cast<std::size_t>(c)] = tagged(list.a[c], list.b[c]);

  // (0,3) and (5,6) end; (0,2), (1,4), (3,4), (6,9) start; (0,1), (1,2), (2,7) survive.
  list.rebuild({0, 0, 0, 1, 1, 2, 3, 6}, {1, 2, 3, 2, 4, 7, 4, 9});
  ASSERT_EQ(list.size(), 8);
  const std::vector<bool> survives{true, false, true, true, false, true, false, false};
  for (Index c = 0; c < list.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    const ContactHistory& h = list.history[k];
    if (survives[k]) {
      EXPECT_EQ(h.shear_force, tagged(list.a[k], list.b[k]).shear_force) << "pair " << c;
      EXPECT_EQ(h.rolling_angle, tagged(list.a[k], list.b[k]).rolling_angle) << "pair " << c;
      EXPECT_EQ(h.normal, Vec3::UnitX());
    } else {
      EXPECT_EQ(h.shear_force, Vec3::Zero()) << "new pair " << c << " starts without history";
      EXPECT_EQ(h.normal, Vec3::Zero());
    }
  }
  // Per-step outputs are reset and sized with the list.
  EXPECT_EQ(list.force.size(), 8u);
  EXPECT_EQ(list.torque_b.size(), 8u);
  EXPECT_EQ(list.active_count(), 0);  // no stiffness was ever set
}

TEST(ContactList, RebuildToEmptyAndBack) {
  ContactList list;
  list.rebuild({1}, {2});
  list.history[0] = tagged(1, 2);
  list.rebuild({}, {});
  EXPECT_EQ(list.size(), 0);
  list.rebuild({1}, {2});
  EXPECT_EQ(list.history[0].shear_force, Vec3::Zero());  // a pair that left the list forgets
}

TEST(ContactAdjacency, ListsEachParticlesContactsInContactOrder) {
  ContactList list;
  list.rebuild({0, 0, 1, 2}, {1, 3, 3, 3});
  ContactAdjacency adj;
  adj.build(list, 5);
  // As A: contiguous rows of the (a, b)-sorted list.
  EXPECT_EQ(adj.first, (std::vector<Index>{0, 2, 3, 4, 4, 4}));
  // As B: contact indices in increasing order.
  ASSERT_EQ(adj.b_offset.size(), 6u);
  auto as_b = [&](Index i) {
    return std::vector<Index>(adj.b_entry.begin() + adj.b_offset[static_cast<std::size_t>(i)],
                              adj.b_entry.begin() + adj.b_offset[static_cast<std::size_t>(i) + 1]);
  };
  EXPECT_TRUE(as_b(0).empty());
  EXPECT_EQ(as_b(1), (std::vector<Index>{0}));
  EXPECT_TRUE(as_b(2).empty());
  EXPECT_EQ(as_b(3), (std::vector<Index>{1, 2, 3}));
  EXPECT_TRUE(as_b(4).empty());
  // Largest B of the rows before i: none before row 0, pairs (0,1), (0,3) before row 1, ...
  EXPECT_EQ(adj.b_reach, (std::vector<Index>{-1, 3, 3, 3, 3, 3}));
}

TEST(ContactAdjacency, ReachOfEarlierRowsIsTheirLargestB) {
  ContactList list;
  list.rebuild({0, 1, 1, 3}, {2, 2, 4, 5});
  ContactAdjacency adj;
  adj.build(list, 6);
  // Rows 0, 1, 3 reach B = 2, 4, 5; row 2 is empty.
  EXPECT_EQ(adj.b_reach, (std::vector<Index>{-1, 2, 4, 4, 5, 5, 5}));
}

TEST(ContactList, RebuildKeepsTheStiffnessOfTheLastEvaluationForSurvivingPairs) {
  // The time-step bound right after a rebuild reads normal_stiffness: surviving pairs keep
  // the K_N of the last force evaluation, new pairs (not touching then) have none. This also
  // marks every pair that carries history, so a pair that stops touching right after a
  // rebuild still forgets it.
  ContactList list;
  list.rebuild({0, 1}, {1, 2});
  list.normal_stiffness = {5e5, 0.0};
  list.history[0] = tagged(0, 1);
  list.rebuild({0, 1, 2}, {1, 2, 3});
  EXPECT_EQ(list.normal_stiffness, (std::vector<double>{5e5, 0.0, 0.0}));
  EXPECT_EQ(list.active_count(), 1);
  EXPECT_EQ(list.force[0], Vec3::Zero());  // outputs of the coming step start from zero
}
