#include "core/blend/barycentric_blend.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>

#include "core/blend/knn_blend.hpp"
#include "core/text.hpp"

namespace reachdb::blend {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using Point = Kernel::Point_3;

// Barycentric coordinates a hair below zero are rounding of a goal on a face.
constexpr double kOnFace = 1e-12;

// Equal-width bins over [lo, hi]; one bin when the axis does not vary.
struct Bins {
    double lo = 0, width = 0;
    int count = 1;
    int of(double x) const {
        if (count == 1 || !(width > 0)) return 0;
        return std::clamp(int(std::floor((x - lo) / width)), 0, count - 1);
    }
};

struct Cell {
    std::vector<std::size_t> examples;
    Delaunay delaunay;  // dimension 3 when the goals span a volume
};

class BarycentricBlend : public BlendMethod {
  public:
    MethodKind kind() const override { return MethodKind::kBarycentric; }
    BarycentricBlend(const ExampleSet& set, const BlendOptions& options)
        : set_(set), options_(options) {
        double hmin = INFINITY, hmax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
        for (std::size_t i = 0; i < set.size(); ++i) {
            const ReachParams& p = set.motion(i).params;
            hmin = std::min(hmin, p.height_m), hmax = std::max(hmax, p.height_m);
            vmin = std::min(vmin, p.velocity_mps), vmax = std::max(vmax, p.velocity_mps);
        }
        const int varying = (set.scale()[0] > 0) + (set.scale()[1] > 0);
        const double cells = std::max(1.0, double(set.size()) / options.cell_examples);
        const int per_axis =
            varying == 0 ? 1 : std::max(1, int(std::round(std::pow(cells, 1.0 / varying))));
        const auto bins = [per_axis](double lo, double hi, bool vary) {
            Bins b;
            b.lo = lo;
            b.count = vary ? per_axis : 1;
            b.width = (hi - lo) / b.count;
            return b;
        };
        heights_ = bins(hmin, hmax, set.scale()[0] > 0);
        velocities_ = bins(vmin, vmax, set.scale()[1] > 0);
        cells_.resize(std::size_t(heights_.count * velocities_.count));
        for (std::size_t i = 0; i < set.size(); ++i)
            cells_[cell_of(set.motion(i).params)].examples.push_back(i);
        for (Cell& c : cells_) {
            std::vector<std::pair<Point, std::size_t>> points;
            points.reserve(c.examples.size());
            for (std::size_t i : c.examples) {
                const Vec3& g = set.motion(i).params.goal_ws;
                points.emplace_back(Point(g.x(), g.y(), g.z()), i);
            }
            c.delaunay.insert(points.begin(), points.end());
        }
    }

    BlendWeights weights(const ReachParams& request) const override {
        const Cell& cell = cells_[cell_of(request)];
        if (cell.examples.empty()) return nearest_goals(cell, request, "its cell is empty");
        if (cell.delaunay.dimension() < 3)
            return nearest_goals(cell, request, "its cell's goals span no volume");
        const Vec3& g = request.goal_ws;
        Delaunay::Locate_type type;
        int li = 0, lj = 0;
        const auto found = cell.delaunay.locate(Point(g.x(), g.y(), g.z()), type, li, lj);
        if (type == Delaunay::VERTEX) {
            BlendWeights w;
            w.examples = {found->vertex(li)->info()};
            w.weights = {1.0};
            return w;
        }
        if (type == Delaunay::OUTSIDE_CONVEX_HULL || type == Delaunay::OUTSIDE_AFFINE_HULL ||
            cell.delaunay.is_infinite(found))
            return nearest_goals(cell, request, "the goal is outside the hull of its cell's goals");
        // g = sum_i b_i v_i, sum_i b_i = 1: solve for b_1..b_3 on the edges from v_0.
        std::array<Vec3, 4> v;
        for (int i = 0; i < 4; ++i) {
            const Point& p = found->vertex(i)->point();
            v[std::size_t(i)] = Vec3(p.x(), p.y(), p.z());
        }
        Eigen::Matrix3d edges;
        for (int i = 0; i < 3; ++i) edges.col(i) = v[std::size_t(i) + 1] - v[0];
        const Vec3 b = edges.fullPivLu().solve(g - v[0]);
        const std::array<double, 4> bary = {1 - b.sum(), b[0], b[1], b[2]};
        BlendWeights w;
        double sum = 0;
        for (int i = 0; i < 4; ++i) {
            const double x = bary[std::size_t(i)];
            if (x <= kOnFace) continue;
            w.examples.push_back(found->vertex(i)->info());
            w.weights.push_back(x);
            sum += x;
        }
        for (double& x : w.weights) x /= sum;
        return w;
    }

    std::size_t memory_bytes() const override {
        std::size_t bytes = 0;
        for (const Cell& c : cells_)
            bytes += c.examples.capacity() * sizeof(std::size_t) +
                     c.delaunay.number_of_vertices() * sizeof(Tds::Vertex) +
                     c.delaunay.number_of_cells() * sizeof(Tds::Cell);
        return bytes;
    }

  private:
    std::size_t cell_of(const ReachParams& p) const {
        return std::size_t(heights_.of(p.height_m) * velocities_.count +
                           velocities_.of(p.velocity_mps));
    }

    // The fallback: the cell's examples nearest the goal (the whole set's
    // nearest in parameter space when the cell is empty).
    BlendWeights nearest_goals(const Cell& cell, const ReachParams& request,
                               const std::string& why) const {
        std::vector<std::size_t> index;
        std::vector<double> distance;
        const std::size_t k = std::size_t(options_.fallback_k);
        if (cell.examples.empty()) {
            set_.nearest(set_.scaled(request), k, index, distance);
        } else {
            std::vector<std::pair<double, std::size_t>> d;
            for (std::size_t i : cell.examples)
                d.emplace_back((set_.motion(i).params.goal_ws - request.goal_ws).norm(), i);
            const std::size_t m = std::min(k, d.size());
            std::partial_sort(d.begin(), d.begin() + std::ptrdiff_t(m), d.end());
            for (std::size_t i = 0; i < m; ++i) {
                index.push_back(d[i].second);
                distance.push_back(d[i].first);
            }
        }
        BlendWeights w = inverse_distance_weights(index, distance, 2);
        w.fallback = true;
        w.note = cat(why, ": the ", index.size(), " nearest examples, inverse-distance weights");
        return w;
    }

    const ExampleSet& set_;
    BlendOptions options_;
    Bins heights_, velocities_;
    std::vector<Cell> cells_;
};
}  // namespace

Result<std::unique_ptr<BlendMethod>> make_barycentric(const ExampleSet& set,
                                                      const BlendOptions& options) {
    REACHDB_TRY(options.validate());
    return std::unique_ptr<BlendMethod>(std::make_unique<BarycentricBlend>(set, options));
}

}  // namespace reachdb::blend
