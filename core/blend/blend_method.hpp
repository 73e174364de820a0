#pragma once
// Classic motion blending: a method turns a request into weights over the
// example motions (core/blend/example_set.hpp), the blend of those examples
// becomes a motion through the network's own synthesis (spline, end
// anchoring, IK post-processing: nn::synthesize_keyframes).
//  - knn: the k nearest examples in the scaled parameter space, inverse
//    distance weights (Shepard 1968; Kovar & Gleicher 2004);
//  - rbf: radial basis functions with a linear term (Rose, Cohen &
//    Bodenheimer 1998, "Verbs and Adverbs"), fitted on the k nearest
//    examples of each request;
//  - barycentric: the tetrahedron of a 3-D Delaunay tetrahedralisation of
//    the goal positions (CGAL) holding the goal, within the request's
//    height x velocity cell (Feng, Huang, Kallmann & Shapiro 2012).
#include <memory>
#include <string_view>

#include "core/blend/example_set.hpp"

namespace reachdb::blend {

enum class MethodKind { kKnn, kRbf, kBarycentric };
std::string_view method_name(MethodKind kind);
// "knn", "rbf" or "barycentric"; any other text is refused.
Result<MethodKind> parse_method(std::string_view text);

struct BlendOptions {
    int knn_k = 8;            // knn: examples blended
    double knn_power = 2;     // knn: weights 1 / distance^power
    int rbf_k = 32;           // rbf: examples the local fit uses (more than the 10 linear terms)
    int cell_examples = 400;  // barycentric: examples per height x velocity cell, about
    int fallback_k = 4;       // barycentric outside the hull: nearest goals blended

    Status validate() const;
};

class BlendMethod {
  public:
    virtual ~BlendMethod() = default;
    virtual MethodKind kind() const = 0;
    // Weights summing to one; non-negative for knn and barycentric (rbf's
    // cardinal weights may be negative: it extrapolates linearly).
    virtual BlendWeights weights(const ReachParams& request) const = 0;
    // Bytes the method holds besides the examples' keyframes.
    virtual std::size_t memory_bytes() const = 0;
};

// A method over `set` (which must outlive it).
Result<std::unique_ptr<BlendMethod>> make_method(MethodKind kind, const ExampleSet& set,
                                                 const BlendOptions& options = {});

// The motion source of a method's motions in a library.
MotionSource blended_source(MethodKind kind);

// The method as a maker of motions (both must outlive the maker), each
// motion's source the method's.
nn::MotionMaker blend_maker(const BlendMethod& method, const ExampleSet& set);

}  // namespace reachdb::blend
