#include "core/blend/blend_method.hpp"

#include "core/blend/barycentric_blend.hpp"
#include "core/blend/knn_blend.hpp"
#include "core/blend/rbf_blend.hpp"
#include "core/text.hpp"

namespace reachdb::blend {

std::string_view method_name(MethodKind kind) {
    switch (kind) {
        case MethodKind::kKnn:
            return "knn";
        case MethodKind::kRbf:
            return "rbf";
        case MethodKind::kBarycentric:
            return "barycentric";
    }
    return "";
}

Result<MethodKind> parse_method(std::string_view text) {
    for (MethodKind k : {MethodKind::kKnn, MethodKind::kRbf, MethodKind::kBarycentric})
        if (method_name(k) == text) return k;
    return Error{cat("blending method '", text, "' is unknown: valid are knn, rbf, barycentric")};
}

MotionSource blended_source(MethodKind kind) {
    switch (kind) {
        case MethodKind::kKnn:
            return MotionSource::kKnn;
        case MethodKind::kRbf:
            return MotionSource::kRbf;
        case MethodKind::kBarycentric:
            return MotionSource::kBarycentric;
    }
    return MotionSource::kKnn;
}

Status BlendOptions::validate() const {
    if (knn_k < 1) return Error{cat("knn k ", knn_k, " is invalid: valid is at least 1")};
    if (!(knn_power > 0) || !std::isfinite(knn_power))
        return Error{cat("knn power ", knn_power, " is invalid: valid is a positive number")};
    if (rbf_k < 1) return Error{cat("rbf k ", rbf_k, " is invalid: valid is at least 1")};
    if (cell_examples < 1)
        return Error{cat("cell examples ", cell_examples, " is invalid: valid is at least 1")};
    if (fallback_k < 1)
        return Error{cat("fallback k ", fallback_k, " is invalid: valid is at least 1")};
    return {};
}

Result<std::unique_ptr<BlendMethod>> make_method(MethodKind kind, const ExampleSet& set,
                                                 const BlendOptions& options) {
    REACHDB_TRY(options.validate());
    switch (kind) {
        case MethodKind::kKnn:
            return make_knn(set, options);
        case MethodKind::kRbf:
            return make_rbf(set, options);
        case MethodKind::kBarycentric:
            return make_barycentric(set, options);
    }
    return Error{"unknown blending method"};
}

nn::MotionMaker blend_maker(const BlendMethod& method, const ExampleSet& set) {
    return [&method, &set](std::span<const ReachParams> requests, const nn::SynthesisParams& sp) {
        std::vector<nn::KeyframeRequest> blended(requests.size());
        for (std::size_t i = 0; i < requests.size(); ++i)
            blended[i] = blend_keyframes(set, method.weights(requests[i]), requests[i]);
        auto motions = nn::synthesize_keyframes(blended, sp);
        if (motions)
            for (nn::SynthesizedMotion& m : *motions)
                m.motion.source = blended_source(method.kind());
        return motions;
    };
}

}  // namespace reachdb::blend
