#include "db/goal_rtree.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/text.hpp"

namespace reachdb::db {

namespace {

// The shadow tables of `CREATE VIRTUAL TABLE motion_goals USING rtree(id,
// min_x, max_x, min_y, max_y, min_z, max_z, +x, +y, +z)` (db/schema.cpp).
constexpr std::string_view kReadNodeSql = "SELECT data FROM motion_goals_node WHERE nodeno = ?1";
constexpr std::string_view kWriteNodeSql =
    "INSERT OR REPLACE INTO motion_goals_node (nodeno, data) VALUES (?1, ?2)";
constexpr std::string_view kWriteParentSql =
    "INSERT OR REPLACE INTO motion_goals_parent (nodeno, parentnode) VALUES (?1, ?2)";
constexpr std::string_view kInsertRowSql =
    "INSERT INTO motion_goals_rowid (rowid, nodeno, a0, a1, a2) VALUES (?1, ?2, ?3, ?4, ?5)";
constexpr std::string_view kMoveRowSql =
    "UPDATE motion_goals_rowid SET nodeno = ?2 WHERE rowid = ?1";

constexpr int64_t kRootNode = 1;              // SQLite's R*Tree root is always node 1
constexpr int kDims = 3;                      // x, y, z
constexpr size_t kCellBytes = 8 + 8 * kDims;  // rowid or child node, then min/max float32 per axis
constexpr size_t kNodeHeaderBytes = 4;        // depth (root only), cell count: big-endian u16 each

// SQLite's rounding of a double to the float32 bound of a box (rtree.c
// rtreeValueDown / rtreeValueUp): a float never inside the value, so the box
// always contains the exact goal. Same factors, so a goal gets the box SQLite
// itself would store.
constexpr double kRoundTowardsZero = 1.0 - 1.0 / 8388608.0;
constexpr double kRoundAwayFromZero = 1.0 + 1.0 / 8388608.0;
float round_down(double d) {
    float f = static_cast<float>(d);
    if (f > d) f = static_cast<float>(d * (d < 0 ? kRoundAwayFromZero : kRoundTowardsZero));
    return f;
}
float round_up(double d) {
    float f = static_cast<float>(d);
    if (f < d) f = static_cast<float>(d * (d < 0 ? kRoundTowardsZero : kRoundAwayFromZero));
    return f;
}

// [min_x, max_x, min_y, max_y, min_z, max_z], R*Tree column order.
using Box = std::array<float, 2 * kDims>;

struct Cell {
    int64_t id = 0;  // a motion id in a leaf, a child node number above
    Box box{};
};

Box united(const Box& a, const Box& b) {
    Box u;
    for (int i = 0; i < kDims; ++i) {
        u[2 * i] = std::min(a[2 * i], b[2 * i]);
        u[2 * i + 1] = std::max(a[2 * i + 1], b[2 * i + 1]);
    }
    return u;
}
double volume(const Box& b) {
    double v = 1;
    for (int i = 0; i < kDims; ++i) v *= static_cast<double>(b[2 * i + 1]) - b[2 * i];
    return v;
}
double margin(const Box& b) {
    double m = 0;
    for (int i = 0; i < kDims; ++i) m += static_cast<double>(b[2 * i + 1]) - b[2 * i];
    return m;
}
double overlap(const Box& a, const Box& b) {
    double v = 1;
    for (int i = 0; i < kDims; ++i) {
        const double lo = std::max(a[2 * i], b[2 * i]), hi = std::min(a[2 * i + 1], b[2 * i + 1]);
        if (hi <= lo) return 0;
        v *= hi - lo;
    }
    return v;
}
Box bounds(std::span<const Cell> cells) {
    Box b = cells.front().box;
    for (const Cell& c : cells.subspan(1)) b = united(b, c.box);
    return b;
}

// Big-endian fields of the node format.
void put_be(uint8_t* p, uint64_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i, v >>= 8) p[i] = static_cast<uint8_t>(v);
}
uint64_t get_be(const uint8_t* p, int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
    return v;
}

// R* split (Beckmann et al. 1990, "The R*-tree", section 4.2): the axis whose
// sorted distributions have the least total margin, then on it the
// distribution with the least overlap, ties by least total volume. Each side
// keeps at least min_cells.
std::pair<std::vector<Cell>, std::vector<Cell>> split_cells(std::vector<Cell> cells,
                                                            size_t min_cells) {
    const size_t n = cells.size();
    std::vector<Box> prefix(n), suffix(n);
    auto sort_by = [&](int axis, bool by_upper) {
        const int first = 2 * axis + (by_upper ? 1 : 0), second = 2 * axis + (by_upper ? 0 : 1);
        std::sort(cells.begin(), cells.end(), [&](const Cell& a, const Cell& b) {
            if (a.box[first] != b.box[first]) return a.box[first] < b.box[first];
            if (a.box[second] != b.box[second]) return a.box[second] < b.box[second];
            return a.id < b.id;
        });
        prefix[0] = cells[0].box;
        for (size_t i = 1; i < n; ++i) prefix[i] = united(prefix[i - 1], cells[i].box);
        suffix[n - 1] = cells[n - 1].box;
        for (size_t i = n - 1; i-- > 0;) suffix[i] = united(suffix[i + 1], cells[i].box);
    };
    // A distribution k puts cells [0, k) on the left and [k, n) on the right.
    int best_axis = 0;
    bool best_upper = false;
    double best_margin = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < kDims; ++axis)
        for (bool by_upper : {false, true}) {
            sort_by(axis, by_upper);
            double m = 0;
            for (size_t k = min_cells; k + min_cells <= n; ++k)
                m += margin(prefix[k - 1]) + margin(suffix[k]);
            if (m < best_margin) {
                best_margin = m;
                best_axis = axis;
                best_upper = by_upper;
            }
        }
    sort_by(best_axis, best_upper);
    size_t best_k = min_cells;
    double best_overlap = std::numeric_limits<double>::infinity(), best_volume = best_overlap;
    for (size_t k = min_cells; k + min_cells <= n; ++k) {
        const double o = overlap(prefix[k - 1], suffix[k]);
        const double v = volume(prefix[k - 1]) + volume(suffix[k]);
        if (o < best_overlap || (o == best_overlap && v < best_volume)) {
            best_overlap = o;
            best_volume = v;
            best_k = k;
        }
    }
    std::vector<Cell> right(cells.begin() + static_cast<std::ptrdiff_t>(best_k), cells.end());
    cells.resize(best_k);
    return {std::move(cells), std::move(right)};
}

struct Node {
    int64_t nodeno = 0;
    int64_t parent = 0;  // 0 for the root
    int height = 0;      // 0 = leaf
    std::vector<Cell> cells;
    bool dirty = false;
};

// One batch: the nodes it touched, in memory until written back once each.
class BatchInsert {
  public:
    explicit BatchInsert(Library& library) : library_(library) {}

    Status run(std::span<const GoalEntry> goals) {
        REACHDB_TRY(load_root());
        for (const GoalEntry& g : goals) batch_ids_.insert(g.motion_id);
        for (const GoalEntry& g : goals) {
            Cell cell{g.motion_id, {}};
            for (int a = 0; a < kDims; ++a) {
                cell.box[2 * a] = round_down(g.goal_ws[a]);
                cell.box[2 * a + 1] = round_up(g.goal_ws[a]);
            }
            auto leaf = choose_leaf(cell.box);
            if (!leaf) return leaf.error();
            (*leaf)->cells.push_back(cell);
            (*leaf)->dirty = true;
            row_leaf_[g.motion_id] = (*leaf)->nodeno;
            if ((*leaf)->cells.size() > max_cells_) split(**leaf);
        }
        return write_back(goals);
    }

  private:
    Status load_root() {
        auto next = library_.connection().query_int(
            "SELECT coalesce(max(nodeno), 0) + 1 FROM motion_goals_node");
        if (!next) return next.error();
        next_nodeno_ = first_new_nodeno_ = *next;
        auto root = load(kRootNode, 0, -1);
        if (!root) return root.error();
        return {};
    }

    // Read a node once per batch; height -1 = the root (its depth is in the node).
    Result<Node*> load(int64_t nodeno, int64_t parent, int height) {
        if (auto it = nodes_.find(nodeno); it != nodes_.end()) {
            if (it->second.parent != parent) return corrupt(nodeno, "has two parents");
            return &it->second;
        }
        auto stmt = library_.cached(kReadNodeSql);
        if (!stmt) return stmt.error();
        Statement& s = **stmt;
        s.bind(1, nodeno);
        auto row = s.step();
        if (!row) return row.error();
        if (!*row) return corrupt(nodeno, "is missing");
        const std::span<const uint8_t> data = s.column_blob(0);
        if (nodeno == kRootNode) {
            node_bytes_ = data.size();
            if (node_bytes_ < kNodeHeaderBytes + 2 * kCellBytes)
                return corrupt(nodeno, "is too small");
            max_cells_ = (node_bytes_ - kNodeHeaderBytes) / kCellBytes;
            min_cells_ = std::max<size_t>(1, max_cells_ / 3);  // SQLite's RTREE_MINCELLS
            height = static_cast<int>(get_be(data.data(), 2));
        }
        if (data.size() != node_bytes_) return corrupt(nodeno, "has the wrong size");
        Node node;
        node.nodeno = nodeno;
        node.parent = parent;
        node.height = height;
        const size_t count = get_be(data.data() + 2, 2);
        if (count > max_cells_ || (count == 0 && nodeno != kRootNode))
            return corrupt(nodeno, "has a bad cell count");
        node.cells.resize(count);
        for (size_t i = 0; i < count; ++i) {
            const uint8_t* p = data.data() + kNodeHeaderBytes + i * kCellBytes;
            node.cells[i].id = static_cast<int64_t>(get_be(p, 8));
            for (int c = 0; c < 2 * kDims; ++c) {
                const auto bits = static_cast<uint32_t>(get_be(p + 8 + 4 * c, 4));
                std::memcpy(&node.cells[i].box[c], &bits, sizeof bits);
            }
        }
        s.reset();
        return &nodes_.emplace(nodeno, std::move(node)).first->second;
    }

    Error corrupt(int64_t nodeno, std::string_view what) {
        return Error{cat("library '", library_.path(), "': goal R*Tree node ", nodeno, " ", what,
                         " (the R*Tree is damaged: run reachdb check)")};
    }

    // Guttman's ChooseLeaf as SQLite does it: the child needing the least
    // volume enlargement, ties by the smaller volume; each chosen child's box
    // grows to hold the new goal on the way down.
    Result<Node*> choose_leaf(const Box& box) {
        Node* node = &nodes_.at(kRootNode);
        while (node->height > 0) {
            if (node->cells.empty()) return corrupt(node->nodeno, "is an empty inner node");
            size_t best = 0;
            double best_growth = 0, best_volume = 0;
            for (size_t i = 0; i < node->cells.size(); ++i) {
                const double v = volume(node->cells[i].box);
                const double growth = volume(united(node->cells[i].box, box)) - v;
                if (i == 0 || growth < best_growth || (growth == best_growth && v < best_volume)) {
                    best = i;
                    best_growth = growth;
                    best_volume = v;
                }
            }
            Cell& chosen = node->cells[best];
            const Box grown = united(chosen.box, box);
            if (grown != chosen.box) {
                chosen.box = grown;
                node->dirty = true;
            }
            auto child = load(chosen.id, node->nodeno, node->height - 1);
            if (!child) return child.error();
            node = *child;
        }
        return node;
    }

    Node& new_node(int64_t parent, int height, std::vector<Cell> cells) {
        const int64_t nodeno = next_nodeno_++;
        Node& n = nodes_[nodeno];
        n.nodeno = nodeno;
        n.parent = parent;
        n.height = height;
        n.cells = std::move(cells);
        n.dirty = true;
        node_parent_[nodeno] = parent;
        adopt(n);
        return n;
    }

    // Point the cells of n (rows or child nodes) at n.
    void adopt(const Node& n) {
        for (const Cell& c : n.cells) {
            if (n.height == 0) {
                row_leaf_[c.id] = n.nodeno;
            } else {
                node_parent_[c.id] = n.nodeno;
                if (auto it = nodes_.find(c.id); it != nodes_.end()) it->second.parent = n.nodeno;
            }
        }
    }

    // How many of a node's cells were written by earlier batches: rows or
    // child nodes whose shadow-table entry must be updated if they move.
    size_t old_cells(const std::vector<Cell>& cells, int height) const {
        size_t n = 0;
        for (const Cell& c : cells)
            n += (height == 0 ? batch_ids_.count(c.id) == 0 : c.id < first_new_nodeno_) ? 1 : 0;
        return n;
    }

    // An overfull node splits in two; the root instead moves its cells into
    // two new children and the tree grows a level (as SQLite's SplitNode).
    void split(Node& node) {
        auto [left, right] = split_cells(std::move(node.cells), min_cells_);
        node.dirty = true;
        if (node.nodeno == kRootNode) {
            const Box lb = bounds(left), rb = bounds(right);
            const int64_t l = new_node(kRootNode, node.height, std::move(left)).nodeno;
            const int64_t r = new_node(kRootNode, node.height, std::move(right)).nodeno;
            node.cells = {Cell{l, lb}, Cell{r, rb}};
            ++node.height;
            return;
        }
        // Either half may stay in the node: keep the one whose cells would
        // otherwise have to be pointed at a new node in the shadow tables
        // (rows or child nodes from earlier batches), so fewer old rows move.
        if (old_cells(right, node.height) > old_cells(left, node.height)) std::swap(left, right);
        node.cells = std::move(left);
        const Box rb = bounds(right);
        const int64_t r = new_node(node.parent, node.height, std::move(right)).nodeno;
        Node& parent = nodes_.at(node.parent);
        for (Cell& c : parent.cells)
            if (c.id == node.nodeno) c.box = bounds(node.cells);
        parent.cells.push_back(Cell{r, rb});
        parent.dirty = true;
        if (parent.cells.size() > max_cells_) split(parent);
    }

    Status write_back(std::span<const GoalEntry> goals) {
        std::vector<const Node*> dirty;
        for (const auto& [nodeno, node] : nodes_)
            if (node.dirty) dirty.push_back(&node);
        std::sort(dirty.begin(), dirty.end(),
                  [](const Node* a, const Node* b) { return a->nodeno < b->nodeno; });
        std::vector<uint8_t> blob(node_bytes_);
        for (const Node* n : dirty) {
            std::fill(blob.begin(), blob.end(), uint8_t{0});
            if (n->nodeno == kRootNode) put_be(blob.data(), static_cast<uint64_t>(n->height), 2);
            put_be(blob.data() + 2, n->cells.size(), 2);
            for (size_t i = 0; i < n->cells.size(); ++i) {
                uint8_t* p = blob.data() + kNodeHeaderBytes + i * kCellBytes;
                put_be(p, static_cast<uint64_t>(n->cells[i].id), 8);
                for (int c = 0; c < 2 * kDims; ++c) {
                    uint32_t bits = 0;
                    std::memcpy(&bits, &n->cells[i].box[c], sizeof bits);
                    put_be(p + 8 + 4 * c, bits, 4);
                }
            }
            auto s = library_.cached(kWriteNodeSql);
            if (!s) return s.error();
            (*s)->bind(1, n->nodeno);
            (*s)->bind_blob_static(2, blob);
            REACHDB_TRY((*s)->run());
        }
        REACHDB_TRY(write_pairs(node_parent_, kWriteParentSql));
        // The batch's rows with their exact goals, then older rows a split moved.
        for (const GoalEntry& g : goals) {
            auto s = library_.cached(kInsertRowSql);
            if (!s) return s.error();
            const auto leaf = row_leaf_.find(g.motion_id);
            if (leaf == row_leaf_.end())
                return Error{cat("goal of motion ", g.motion_id, " is twice in the batch")};
            (*s)->bind(1, g.motion_id);
            (*s)->bind(2, leaf->second);
            for (int a = 0; a < kDims; ++a) (*s)->bind(3 + a, g.goal_ws[a]);
            if (auto r = (*s)->run(); !r)
                return Error{cat("goal of motion ", g.motion_id, ": ", r.error().message)};
            row_leaf_.erase(leaf);
        }
        return write_pairs(row_leaf_, kMoveRowSql);
    }

    // Each (key, value) bound as ?1, ?2 of `sql`, in key order (the writes
    // do not depend on the hash map's order).
    Status write_pairs(const std::unordered_map<int64_t, int64_t>& pairs, std::string_view sql) {
        std::vector<std::pair<int64_t, int64_t>> sorted(pairs.begin(), pairs.end());
        std::sort(sorted.begin(), sorted.end());
        for (const auto& [key, value] : sorted) {
            auto s = library_.cached(sql);
            if (!s) return s.error();
            (*s)->bind(1, key);
            (*s)->bind(2, value);
            REACHDB_TRY((*s)->run());
        }
        return {};
    }

    Library& library_;
    // unordered_map keeps references to its elements valid as it grows.
    std::unordered_map<int64_t, Node> nodes_;
    std::unordered_map<int64_t, int64_t> row_leaf_;     // rowid -> leaf, rows to (re)write
    std::unordered_map<int64_t, int64_t> node_parent_;  // node -> parent, to (re)write
    size_t node_bytes_ = 0, max_cells_ = 0, min_cells_ = 0;
    int64_t next_nodeno_ = 0, first_new_nodeno_ = 0;
    std::unordered_set<int64_t> batch_ids_;  // the motions of this batch
};

}  // namespace

bool goal_rtree_batch_supported() {
    const int v = sqlite3_libversion_number();
    return v >= 3024000 && v < 3041000;
}

Status insert_goals(Library& library, std::span<const GoalEntry> goals) {
    if (goals.empty()) return {};
    if (!library.connection().in_transaction())
        return Error{"insert_goals needs an open WriteTransaction"};
    for (const GoalEntry& g : goals)
        if (!g.goal_ws.allFinite())
            return Error{cat("goal of motion ", g.motion_id, " is not finite")};
    BatchInsert batch(library);
    REACHDB_TRY(batch.run(goals));
    // The tree is written outside SQLite's R*Tree module: check it before the
    // caller commits, so a damaged tree is never committed.
    REACHDB_ASSIGN_OR_RETURN(Statement * check,
                             library.cached("SELECT rtreecheck('motion_goals')"));
    REACHDB_ASSIGN_OR_RETURN(const bool row, check->step());
    const std::string verdict = row ? check->column_text(0) : "no result";
    check->reset();
    if (verdict != "ok")
        return corrupt_error(cat("library '", library.path(),
                                 "': the bulk goal insert left a bad R*Tree (", verdict,
                                 "): the batch is rolled back"));
    return {};
}

}  // namespace reachdb::db
