#pragma once
// Batched inserts into the goal R*Tree (motion_goals). SQLite's R*Tree module
// inserts one row per statement: a descent that reads every node on the way
// from its shadow table, a rewrite of the leaf, and on overflow a forced
// reinsert or a split, each node written back at the end of the statement.
// insert_goals does a whole batch in one pass over the same shadow tables
// (motion_goals_node, _rowid, _parent; layout in SQLite's ext/rtree/rtree.c
// header comment): each node it touches is read once and written once, in
// the caller's transaction. The tree it leaves is an ordinary R*Tree that
// SQLite queries, updates, deletes from and checks (rtreecheck) as its own.
#include <cstdint>
#include <span>

#include "core/math.hpp"
#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

struct GoalEntry {
    int64_t motion_id = 0;
    Vec3 goal_ws;  // palm centre at the end, start frame, metres (the exact goal)
};

// True when the linked SQLite's R*Tree module keeps no node in memory from
// one statement to the next (it writes a node back and forgets it when the
// statement releases it), so a shadow-table write between statements is seen
// by its next read. Checked for SQLite 3.24 to 3.40 (Debian 12 ships 3.40.1);
// later versions cache nodes for the whole transaction, so there the store
// inserts goals one row at a time through the virtual table instead.
bool goal_rtree_batch_supported();

// Insert the goals into motion_goals (box = the goal rounded outwards to
// float32 as SQLite rounds it, auxiliary columns = the exact goal) inside
// the caller's open transaction, then check the whole tree (rtreecheck). The
// ids must not be in the tree yet. On failure the caller rolls the
// transaction back. The store uses it only with OpenOptions::bulk_goal_insert.
Status insert_goals(Library& library, std::span<const GoalEntry> goals);

}  // namespace reachdb::db
