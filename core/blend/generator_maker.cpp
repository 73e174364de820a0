#include "core/blend/generator_maker.hpp"

#include "core/text.hpp"

namespace reachdb::blend {

nn::MotionMaker generator_maker(const GenerateOptions& options) {
    return [options](std::span<const ReachParams> requests,
                     const nn::SynthesisParams& sp) -> Result<std::vector<nn::SynthesizedMotion>> {
        GenerateOptions o = options;
        o.fps = sp.fps;
        const long n = long(requests.size());
        std::vector<nn::SynthesizedMotion> out(requests.size());
        std::vector<Status> status(requests.size());
#pragma omp parallel for schedule(dynamic, 4)
        for (long i = 0; i < n; ++i) {
            auto outcome = generate_reach(requests[std::size_t(i)], o);
            if (!outcome) {
                status[std::size_t(i)] = outcome.error();
                continue;
            }
            if (!outcome->accepted()) {
                const Rejected& r = outcome->rejected();
                status[std::size_t(i)] = Error{cat(
                    "the generator rejected it: ", reject_reason_name(r.reason), ": ", r.detail)};
                continue;
            }
            nn::SynthesizedMotion& m = out[std::size_t(i)];
            m.motion = outcome->motion();
            const MotionMetrics& mm = m.motion.metrics;
            m.before = {mm.hand_position_error_m, mm.hand_rotation_error_rad, mm.max_foot_slide_m};
            m.after = m.before;
        }
        for (long i = 0; i < n; ++i)
            if (!status[std::size_t(i)].ok())
                return Error{cat("request ", i, ": ", status[std::size_t(i)].error().message)};
        return out;
    };
}

}  // namespace reachdb::blend
