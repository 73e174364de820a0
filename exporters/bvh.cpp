// BVH text: the reader, the writer and the clip's forward kinematics. The
// humanoid mapping is in bvh_humanoid.cpp.
#include "exporters/bvh.hpp"

#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <limits>

#include "core/text.hpp"

namespace reachdb {

namespace {

// A frame count beyond any real take (9 hours at 30 fps): bounds the memory
// a hostile header can ask for even when the clip has no channels.
constexpr long long kMaxFrames = 1'000'000;
// Frame times from a microsecond (far above any capture rate) to an hour.
constexpr double kMinFrameTimeS = 1e-6;
constexpr double kMaxFrameTimeS = 3600.0;
// CHANNELS takes each of the six channel kinds at most once.
constexpr int kMaxChannelsPerJoint = 6;

constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};

bool is_position(BvhChannel c) { return static_cast<int>(c) <= 2; }
int channel_axis(BvhChannel c) { return static_cast<int>(c) % 3; }

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        const auto lower = [](char ch) {
            return ch >= 'A' && ch <= 'Z' ? char(ch - 'A' + 'a') : ch;
        };
        if (lower(a[i]) != lower(b[i])) return false;
    }
    return true;
}

struct Token {
    std::string_view text;
    int line = 0;
};

// Whitespace-separated tokens with their line numbers. Lines end at LF, CRLF
// or a lone CR; '{' and '}' are tokens of their own only when set apart by
// whitespace, as every BVH writer sets them (so are they for Assimp).
class Lexer {
  public:
    explicit Lexer(std::string_view text) : text_(text) {}

    std::optional<Token> next() {
        skip_space();
        if (pos_ >= text_.size()) return std::nullopt;
        const size_t start = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
        return Token{text_.substr(start, pos_ - start), line_};
    }
    std::optional<Token> peek() {
        const size_t pos = pos_;
        const int line = line_;
        auto t = next();
        pos_ = pos;
        line_ = line;
        return t;
    }
    int line() const { return line_; }

  private:
    static bool is_space(char c) {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    }
    void skip_space() {
        while (pos_ < text_.size() && is_space(text_[pos_])) {
            const char c = text_[pos_++];
            if (c == '\n' || (c == '\r' && (pos_ >= text_.size() || text_[pos_] != '\n'))) ++line_;
        }
    }
    std::string_view text_;
    size_t pos_ = 0;
    int line_ = 1;
};

// A malformed file: the line where reading stopped and what was wrong there.
Error at(int line, const std::string& message) {
    return corrupt_error(cat("line ", line, ": ", message));
}

// A finite decimal number: optional sign, digits, fraction, exponent.
std::optional<double> to_number(std::string_view s) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty() || s.front() == '+') return std::nullopt;
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::optional<long long> to_count(std::string_view s) {
    long long v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0) return std::nullopt;
    return v;
}

std::string shown(std::string_view token) {
    constexpr size_t kShownChars = 40;  // keep messages one short line
    if (token.size() <= kShownChars) return quote(token);
    return quote(cat(token.substr(0, kShownChars), "..."));
}

Result<double> read_number(Lexer& lx, std::string_view what) {
    const auto t = lx.next();
    if (!t) return at(lx.line(), cat("file ends where ", what, " was expected"));
    const auto v = to_number(t->text);
    if (!v)
        return at(t->line, cat("expected ", what, " (a finite number), found ", shown(t->text)));
    return *v;
}

std::optional<BvhChannel> channel_from_name(std::string_view name) {
    for (size_t i = 0; i < kChannelNames.size(); ++i)
        if (iequals(name, kChannelNames[i])) return static_cast<BvhChannel>(i);
    return std::nullopt;
}

struct OpenBlock {
    int joint;
    bool end_site;
    bool offset_seen = false;
    bool channels_seen = false;
};

// The name after ROOT or JOINT: every token on the keyword's line up to '{',
// joined by '_' as Blender's importer joins them. Consumes the '{'.
Result<std::string> read_joint_name(Lexer& lx, const Token& keyword) {
    std::string name;
    while (true) {
        const auto t = lx.peek();
        if (!t || t->line != keyword.line) break;
        lx.next();
        if (t->text == "{") {
            if (name.empty()) return at(t->line, cat("expected a joint name after ", keyword.text));
            return name;
        }
        if (!name.empty()) name += '_';
        name += t->text;
    }
    if (name.empty()) return at(keyword.line, cat("expected a joint name after ", keyword.text));
    const auto brace = lx.next();
    if (!brace || brace->text != "{")
        return at(brace ? brace->line : lx.line(),
                  cat("expected '{' after ", keyword.text, " ", name, ", found ",
                      brace ? shown(brace->text) : std::string("the end of the file")));
    return name;
}

Status read_channels(Lexer& lx, BvhJoint& joint) {
    const auto count_token = lx.next();
    if (!count_token) return at(lx.line(), "file ends where a channel count was expected");
    const auto count = to_count(count_token->text);
    if (!count || *count > kMaxChannelsPerJoint)
        return at(count_token->line,
                  cat("channel count ", shown(count_token->text), " of joint ", joint.name,
                      " is invalid: valid is 0 to ", kMaxChannelsPerJoint));
    for (long long i = 0; i < *count; ++i) {
        const auto t = lx.next();
        if (!t) return at(lx.line(), cat("file ends inside the CHANNELS of joint ", joint.name));
        const auto c = channel_from_name(t->text);
        if (!c)
            return at(t->line, cat("unknown channel ", shown(t->text), " of joint ", joint.name,
                                   ": valid are Xposition Yposition Zposition Xrotation "
                                   "Yrotation Zrotation"));
        for (BvhChannel seen : joint.channels)
            if (seen == *c)
                return at(t->line, cat("channel ", kChannelNames[static_cast<int>(seen)],
                                       " appears twice in joint ", joint.name));
        joint.channels.push_back(*c);
    }
    return {};
}

Status read_hierarchy(Lexer& lx, BvhClip& clip) {
    const auto header = lx.next();
    if (!header || !iequals(header->text, "HIERARCHY"))
        return at(header ? header->line : 1, "expected HIERARCHY at the start of a BVH file");
    std::vector<OpenBlock> open;
    while (true) {
        const auto t = lx.next();
        if (!t) {
            if (open.empty()) return at(lx.line(), "file ends before MOTION");
            const BvhJoint& j = clip.joints[open.back().joint];
            return at(lx.line(),
                      cat("file ends inside ", open.back().end_site ? "the End Site of " : "joint ",
                          j.name, ": missing '}'"));
        }
        const std::string_view word = t->text;
        if (iequals(word, "ROOT") || iequals(word, "JOINT")) {
            const bool root = iequals(word, "ROOT");
            if (root && !open.empty())
                return at(t->line, cat("ROOT inside joint ", clip.joints[open.back().joint].name,
                                       ": a child is a JOINT"));
            if (!root && open.empty()) return at(t->line, "JOINT outside any ROOT");
            if (!root && open.back().end_site) return at(t->line, "JOINT inside an End Site");
            if (clip.joints.size() >= static_cast<size_t>(kBvhMaxJoints))
                return at(t->line, cat("more than ", kBvhMaxJoints, " joints"));
            REACHDB_ASSIGN_OR_RETURN(auto name, read_joint_name(lx, *t));
            BvhJoint joint;
            joint.name = std::move(name);
            joint.parent = root ? -1 : open.back().joint;
            clip.joints.push_back(std::move(joint));
            open.push_back({static_cast<int>(clip.joints.size()) - 1, false});
        } else if (iequals(word, "OFFSET")) {
            if (open.empty()) return at(t->line, "OFFSET outside any joint");
            OpenBlock& block = open.back();
            BvhJoint& joint = clip.joints[block.joint];
            if (block.offset_seen) return at(t->line, cat("second OFFSET in joint ", joint.name));
            Vec3 v;
            for (int a = 0; a < 3; ++a) {
                REACHDB_ASSIGN_OR_RETURN(auto x, read_number(lx, "an OFFSET coordinate"));
                v[a] = x;
            }
            block.offset_seen = true;
            if (block.end_site)
                joint.end_site = v;
            else
                joint.offset = v;
        } else if (iequals(word, "CHANNELS")) {
            if (open.empty()) return at(t->line, "CHANNELS outside any joint");
            if (open.back().end_site) return at(t->line, "CHANNELS inside an End Site");
            BvhJoint& joint = clip.joints[open.back().joint];
            if (open.back().channels_seen)
                return at(t->line, cat("second CHANNELS in joint ", joint.name));
            open.back().channels_seen = true;
            REACHDB_TRY(read_channels(lx, joint));
        } else if (iequals(word, "End")) {
            if (open.empty()) return at(t->line, "End Site outside any joint");
            if (open.back().end_site) return at(t->line, "End Site inside an End Site");
            const auto site = lx.next();
            if (!site || !iequals(site->text, "Site"))
                return at(t->line, "expected 'Site' after 'End'");
            // Some writers name the End Site; skip the rest of its line.
            std::optional<Token> brace;
            while ((brace = lx.next()) && brace->line == site->line && brace->text != "{") {
            }
            if (!brace || brace->text != "{") return at(site->line, "expected '{' after End Site");
            BvhJoint& joint = clip.joints[open.back().joint];
            if (joint.end_site) return at(t->line, cat("second End Site in joint ", joint.name));
            open.push_back({open.back().joint, true});
        } else if (word == "}") {
            if (open.empty()) return at(t->line, "'}' without an open joint");
            const OpenBlock block = open.back();
            const BvhJoint& joint = clip.joints[block.joint];
            if (!block.offset_seen)
                return at(t->line, cat(block.end_site ? "End Site of " : "joint ", joint.name,
                                       " has no OFFSET"));
            open.pop_back();
        } else if (iequals(word, "MOTION")) {
            if (!open.empty())
                return at(t->line, cat("MOTION inside joint ", clip.joints[open.back().joint].name,
                                       ": missing '}'"));
            if (clip.joints.empty()) return at(t->line, "the hierarchy has no ROOT");
            return {};
        } else {
            return at(t->line,
                      cat("unexpected ", shown(word),
                          ": valid here are ROOT, JOINT, OFFSET, CHANNELS, End Site, '}', MOTION"));
        }
    }
}

// "Frames: 12" (also "Frames:12"); returns the count.
Result<long long> read_frame_count(Lexer& lx) {
    const auto t = lx.next();
    if (!t) return at(lx.line(), "file ends where 'Frames:' was expected");
    std::string_view rest;
    constexpr std::string_view kKey = "Frames:";
    if (t->text.size() >= kKey.size() && iequals(t->text.substr(0, kKey.size()), kKey)) {
        rest = t->text.substr(kKey.size());
    } else {
        return at(t->line, cat("expected 'Frames:', found ", shown(t->text)));
    }
    int line = t->line;
    if (rest.empty()) {
        const auto n = lx.next();
        if (!n) return at(lx.line(), "file ends where the frame count was expected");
        rest = n->text;
        line = n->line;
    }
    const auto count = to_count(rest);
    if (!count || *count > kMaxFrames)
        return at(line,
                  cat("frame count ", shown(rest), " is invalid: valid is 0 to ", kMaxFrames));
    return *count;
}

Result<double> read_frame_time(Lexer& lx) {
    const auto frame = lx.next();
    if (!frame || !iequals(frame->text, "Frame"))
        return at(frame ? frame->line : lx.line(), "expected 'Frame Time:'");
    const auto time = lx.next();
    constexpr std::string_view kKey = "Time:";
    if (!time || time->text.size() < kKey.size() ||
        !iequals(time->text.substr(0, kKey.size()), kKey))
        return at(frame->line, "expected 'Frame Time:'");
    std::string_view value = time->text.substr(kKey.size());
    int line = time->line;
    if (value.empty()) {
        const auto v = lx.next();
        if (!v) return at(lx.line(), "file ends where the frame time was expected");
        value = v->text;
        line = v->line;
    }
    const auto seconds = to_number(value);
    if (!seconds || !(*seconds >= kMinFrameTimeS && *seconds <= kMaxFrameTimeS))
        return at(line, cat("frame time ", shown(value), " is invalid: valid is ", kMinFrameTimeS,
                            " to ", kMaxFrameTimeS, " s"));
    return *seconds;
}

Status read_motion(Lexer& lx, BvhClip& clip) {
    REACHDB_ASSIGN_OR_RETURN(auto frame_count, read_frame_count(lx));
    REACHDB_ASSIGN_OR_RETURN(auto frame_time, read_frame_time(lx));
    clip.frame_time_s = frame_time;
    const long long channels = clip.channel_count();
    if (channels * frame_count > kBvhMaxValues)
        return at(lx.line(), cat(frame_count, " frames of ", channels,
                                 " channels exceed the limit of ", kBvhMaxValues, " values"));
    if (channels == 0) {
        // Frame lines would be empty: nothing to read.
        clip.frames.assign(static_cast<size_t>(frame_count), {});
    } else {
        clip.frames.reserve(static_cast<size_t>(frame_count));
        for (long long f = 0; f < frame_count; ++f) {
            auto first = lx.next();
            if (!first)
                return at(lx.line(),
                          cat("file ends after ", f, " of the ", frame_count, " frames declared"));
            std::vector<double> values;
            values.reserve(static_cast<size_t>(channels));
            const int line = first->line;
            for (std::optional<Token> t = first; t;) {
                if (static_cast<long long>(values.size()) >= channels)
                    return at(line, cat("frame ", f, " has more than the ", channels,
                                        " values expected"));
                const auto v = to_number(t->text);
                if (!v)
                    return at(line, cat("frame ", f, ": expected a finite number, found ",
                                        shown(t->text)));
                values.push_back(*v);
                const auto p = lx.peek();
                if (!p || p->line != line) break;
                t = lx.next();
            }
            if (static_cast<long long>(values.size()) != channels)
                return at(line,
                          cat("frame ", f, " has ", values.size(), " values, expected ", channels));
            clip.frames.push_back(std::move(values));
        }
    }
    if (const auto extra = lx.next())
        return at(extra->line,
                  cat("data after the ", frame_count, " frames declared: ", shown(extra->text)));
    return {};
}

void append_fixed(std::string& out, double v) {
    char buf[400];  // the longest finite double in fixed notation fits
    const auto r =
        std::to_chars(buf, buf + sizeof buf, v == 0 ? 0.0 : v, std::chars_format::fixed, 6);
    out.append(buf, r.ptr);
}

std::string writable_name(const std::string& name, size_t index) {
    if (name.empty()) return cat("joint", index);
    std::string s = name;
    for (char& c : s)
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '{' || c == '}') c = '_';
    return s;
}

}  // namespace

std::string_view channel_name(BvhChannel channel) {
    return kChannelNames[static_cast<int>(channel)];
}

int BvhClip::channel_count() const {
    int n = 0;
    for (const BvhJoint& j : joints) n += static_cast<int>(j.channels.size());
    return n;
}

int BvhClip::first_channel(int joint) const {
    int n = 0;
    for (int j = 0; j < joint; ++j) n += static_cast<int>(joints[j].channels.size());
    return n;
}

Result<BvhClip> parse_bvh(std::string_view text, double metres_per_unit) {
    if (!std::isfinite(metres_per_unit) || metres_per_unit <= 0)
        return Error{
            cat("metres per unit ", metres_per_unit, " is invalid: valid is a positive number")};
    constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
    if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
    BvhClip clip;
    clip.metres_per_unit = metres_per_unit;
    Lexer lx(text);
    REACHDB_TRY(read_hierarchy(lx, clip));
    REACHDB_TRY(read_motion(lx, clip));
    return clip;
}

std::string format_bvh(const BvhClip& clip) {
    std::string out = "HIERARCHY\n";
    std::vector<int> open;
    const auto indent = [&](size_t depth) { out.append(depth, '\t'); };
    const auto write_offset = [&](const Vec3& v) {
        out += "OFFSET";
        for (int a = 0; a < 3; ++a) {
            out += ' ';
            append_fixed(out, v[a]);
        }
        out += '\n';
    };
    const auto close = [&] {
        const BvhJoint& j = clip.joints[open.back()];
        if (j.end_site) {
            indent(open.size());
            out += "End Site\n";
            indent(open.size());
            out += "{\n";
            indent(open.size() + 1);
            write_offset(*j.end_site);
            indent(open.size());
            out += "}\n";
        }
        open.pop_back();
        indent(open.size());
        out += "}\n";
    };
    for (size_t i = 0; i < clip.joints.size(); ++i) {
        const BvhJoint& j = clip.joints[i];
        assert(j.parent < static_cast<int>(i));  // depth-first order
        while (!open.empty() && open.back() != j.parent) close();
        indent(open.size());
        out += cat(j.parent < 0 ? "ROOT " : "JOINT ", writable_name(j.name, i), "\n");
        indent(open.size());
        out += "{\n";
        indent(open.size() + 1);
        write_offset(j.offset);
        indent(open.size() + 1);
        out += cat("CHANNELS ", j.channels.size());
        for (BvhChannel c : j.channels) out += cat(" ", channel_name(c));
        out += '\n';
        open.push_back(static_cast<int>(i));
    }
    while (!open.empty()) close();

    char time[64];
    const auto r =
        std::to_chars(time, time + sizeof time, clip.frame_time_s, std::chars_format::general, 10);
    out += cat("MOTION\nFrames: ", clip.frames.size(),
               "\nFrame Time: ", std::string_view(time, r.ptr - time), "\n");
    for (const auto& frame : clip.frames) {
        for (size_t c = 0; c < frame.size(); ++c) {
            if (c) out += ' ';
            append_fixed(out, frame[c]);
        }
        out += '\n';
    }
    return out;
}

namespace {
// Frame -1 (or a clip without frames) is the rest pose: OFFSETs, no rotation.
const double* frame_values(const BvhClip& clip, int frame) {
    if (frame < 0 || clip.frames.empty()) return nullptr;
    assert(frame < static_cast<int>(clip.frames.size()));
    return clip.frames[static_cast<size_t>(frame)].data();
}

Quat local_rotation(const BvhJoint& joint, const double* values) {
    Quat q = Quat::Identity();
    if (!values) return q;
    for (size_t i = 0; i < joint.channels.size(); ++i)
        if (!is_position(joint.channels[i]))
            q = q * axis_rotation(channel_axis(joint.channels[i]), deg_to_rad(values[i]));
    return q;
}

// Position channels replace the OFFSET (missing components are zero), as
// Blender's importer reads them.
Vec3 local_translation(const BvhJoint& joint, const double* values) {
    if (!values) return joint.offset;
    Vec3 t = Vec3::Zero();
    bool has_position = false;
    for (size_t i = 0; i < joint.channels.size(); ++i)
        if (is_position(joint.channels[i])) {
            t[channel_axis(joint.channels[i])] = values[i];
            has_position = true;
        }
    return has_position ? t : joint.offset;
}

struct WorldTransforms {
    std::vector<Vec3> position_m;
    std::vector<Quat> rotation;
};

WorldTransforms world_transforms(const BvhClip& clip, int frame) {
    const double* values = frame_values(clip, frame);
    WorldTransforms w;
    w.position_m.resize(clip.joints.size());
    w.rotation.resize(clip.joints.size());
    size_t base = 0;
    for (size_t j = 0; j < clip.joints.size(); ++j) {
        const BvhJoint& joint = clip.joints[j];
        const double* v = values ? values + base : nullptr;
        base += joint.channels.size();
        const Vec3 t = local_translation(joint, v) * clip.metres_per_unit;
        const Quat r = local_rotation(joint, v);
        if (joint.parent < 0) {
            w.position_m[j] = t;
            w.rotation[j] = r;
        } else {
            const auto p = static_cast<size_t>(joint.parent);
            w.position_m[j] = w.position_m[p] + w.rotation[p] * t;
            w.rotation[j] = w.rotation[p] * r;
        }
    }
    return w;
}
}  // namespace

Quat bvh_local_rotation(const BvhClip& clip, int joint, int frame) {
    const double* values = frame_values(clip, frame);
    return local_rotation(clip.joints[joint],
                          values ? values + clip.first_channel(joint) : nullptr);
}

Vec3 bvh_local_translation_m(const BvhClip& clip, int joint, int frame) {
    const double* values = frame_values(clip, frame);
    return local_translation(clip.joints[joint],
                             values ? values + clip.first_channel(joint) : nullptr) *
           clip.metres_per_unit;
}

std::vector<Vec3> bvh_world_positions(const BvhClip& clip, int frame) {
    return world_transforms(clip, frame).position_m;
}

std::vector<Quat> bvh_world_rotations(const BvhClip& clip, int frame) {
    return world_transforms(clip, frame).rotation;
}

}  // namespace reachdb
