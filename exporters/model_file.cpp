#include "exporters/model_file.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/text.hpp"
#include "exporters/atomic_file.hpp"

// python/reachdb_torch/model_file.py reads and writes the same model layout
// (tests/pytorch_cli): a new version changes it too.
namespace reachdb {

static_assert(std::endian::native == std::endian::little,
              "model files are little-endian; a big-endian build needs byte swaps here");

namespace {
using nn::MatrixRM;
using nn::RowVector;

constexpr char kModelMagic[8] = {'R', 'D', 'B', 'N', 'N', 'M', 'D', 'L'};
constexpr char kCheckpointMagic[8] = {'R', 'D', 'B', 'N', 'N', 'C', 'K', 'P'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;
constexpr std::size_t kChecksumBytes = 8;
// Sanity bounds, checked before allocating, far above any real network.
constexpr std::uint32_t kMaxLayers = 64;
constexpr std::uint32_t kMaxWidth = 1u << 16;
constexpr std::uint32_t kMaxNetworks = 1024;
constexpr std::uint32_t kMaxLabelBytes = 1u << 20;
constexpr std::uint32_t kMaxHistory = 1u << 24;
constexpr std::uint32_t kMaxRows = 1u << 31;

std::uint64_t fnv1a(std::string_view bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
    return h;
}

class Writer {
  public:
    template <class T>
    void put(T v) {
        static_assert(std::is_trivially_copyable_v<T>);
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        out.append(b, sizeof(T));
    }
    void u8(bool v) { put<std::uint8_t>(v ? 1 : 0); }
    void u32(std::uint32_t v) { put(v); }
    void i32(int v) { put<std::int32_t>(v); }
    void i64(long v) { put<std::int64_t>(v); }
    void f64(double v) { put(v); }
    void str(const std::string& s) {
        u32(std::uint32_t(s.size()));
        out += s;
    }
    void floats(const float* p, long n) {
        if (n > 0) out.append(reinterpret_cast<const char*>(p), std::size_t(n) * 4);
    }
    // Each value as IEEE half, rounded to the nearest (Eigen::half).
    void halves(const float* p, long n) {
        for (long i = 0; i < n; ++i) put(Eigen::numext::bit_cast<std::uint16_t>(Eigen::half(p[i])));
    }
    void halves(const Eigen::half* p, long n) {
        if (n > 0) out.append(reinterpret_cast<const char*>(p), std::size_t(n) * 2);
    }
    std::string out;
};

class Reader {
  public:
    Reader(std::string_view bytes, std::string_view name) : b_(bytes), name_(name) {}
    bool failed() const { return !error_.empty(); }
    const std::string& error() const { return error_; }
    void fail(std::string message) {
        if (error_.empty()) error_ = cat(name_, ": ", message);
    }
    template <class T>
    T get(const char* what) {
        T v{};
        if (!need(sizeof(T), what)) return v;
        std::memcpy(&v, b_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    bool u8(const char* what) { return get<std::uint8_t>(what) != 0; }
    std::uint32_t u32(const char* what) { return get<std::uint32_t>(what); }
    int i32(const char* what) { return get<std::int32_t>(what); }
    long i64(const char* what) { return long(get<std::int64_t>(what)); }
    double f64(const char* what) { return get<double>(what); }
    float f32(const char* what) { return get<float>(what); }
    std::uint32_t bounded(const char* what, std::uint32_t max) {
        const std::uint32_t v = u32(what);
        if (v > max) fail(cat(what, " ", v, " is out of range: valid is at most ", max));
        return failed() ? 0 : v;
    }
    std::string str(const char* what) {
        const std::uint32_t n = bounded(what, kMaxLabelBytes);
        if (!need(n, what)) return {};
        std::string s(b_.substr(pos_, n));
        pos_ += n;
        return s;
    }
    void floats(float* p, long n, const char* what) {
        if (n == 0 || !need(std::size_t(n) * 4, what))
            return;  // memcpy of an empty matrix's null data is UB
        std::memcpy(p, b_.data() + pos_, std::size_t(n) * 4);
        pos_ += std::size_t(n) * 4;
    }
    void halves(float* p, long n, const char* what) {
        if (!need(std::size_t(n) * 2, what)) return;
        for (long i = 0; i < n; ++i) {
            std::uint16_t bits = 0;
            std::memcpy(&bits, b_.data() + pos_ + std::size_t(i) * 2, 2);
            p[i] = float(Eigen::numext::bit_cast<Eigen::half>(bits));
        }
        pos_ += std::size_t(n) * 2;
    }
    void halves(Eigen::half* p, long n, const char* what) {
        if (n == 0 || !need(std::size_t(n) * 2, what)) return;
        std::memcpy(static_cast<void*>(p), b_.data() + pos_, std::size_t(n) * 2);
        pos_ += std::size_t(n) * 2;
    }
    std::size_t remaining() const { return b_.size() - pos_; }

  private:
    bool need(std::size_t n, const char* what) {
        if (failed()) return false;
        if (b_.size() - pos_ < n) {
            fail(cat("is truncated: ", what, " needs ", n, " bytes at offset ", pos_, ", ",
                     b_.size() - pos_, " left"));
            return false;
        }
        return true;
    }
    std::string_view b_;
    std::string_view name_;
    std::size_t pos_ = 0;
    std::string error_;
};

// --- pieces -----------------------------------------------------------------

// Weights as `precision` says, biases always float32 (they are few).
void put_mlp(Writer& w, const nn::Mlp& mlp,
             nn::WeightPrecision precision = nn::WeightPrecision::kFloat32) {
    const std::vector<int> dims = mlp.dims();
    w.u32(std::uint32_t(dims.size()));
    for (int d : dims) w.u32(std::uint32_t(d));
    for (const nn::Layer& l : mlp.layers) {
        const bool half = precision == nn::WeightPrecision::kFloat16;
        if (l.halves.size() > 0 && half)
            w.halves(l.halves.data(), l.halves.size());
        else if (l.halves.size() > 0)
            w.floats(l.float_weights().data(), l.halves.size());
        else if (half)
            w.halves(l.weights.data(), l.weights.size());
        else
            w.floats(l.weights.data(), l.weights.size());
        w.floats(l.bias.data(), l.bias.size());
    }
}

nn::Mlp get_mlp(Reader& r, nn::WeightPrecision precision = nn::WeightPrecision::kFloat32) {
    const std::size_t weight_bytes = precision == nn::WeightPrecision::kFloat16 ? 2 : 4;
    nn::Mlp mlp;
    const std::uint32_t n = r.bounded("layer count", kMaxLayers);
    if (r.failed()) return mlp;
    if (n == 1) r.fail("has a network with one layer width: valid is at least 2");
    std::vector<long> dims;
    for (std::uint32_t i = 0; i < n && !r.failed(); ++i) {
        const std::uint32_t d = r.bounded("layer width", kMaxWidth);
        if (!r.failed() && d == 0) r.fail("has a layer of width 0");
        dims.push_back(long(d));
    }
    for (std::size_t l = 0; l + 1 < dims.size() && !r.failed(); ++l) {
        // Check the size before allocating: a damaged width must not ask for gigabytes.
        const std::size_t bytes =
            (std::size_t(dims[l]) * weight_bytes + 4) * std::size_t(dims[l + 1]);
        if (bytes > r.remaining()) {
            r.fail(cat("is truncated: layer ", l + 1, " of ", dims[l], " x ", dims[l + 1],
                       " needs ", bytes, " bytes, ", r.remaining(), " left"));
            break;
        }
        nn::Layer layer{MatrixRM(), RowVector(dims[l + 1])};
        if (precision == nn::WeightPrecision::kFloat16 && nn::kFloat16Products) {
            layer.halves.resize(dims[l], dims[l + 1]);  // kept as float16 (mlp.hpp)
            r.halves(layer.halves.data(), layer.halves.size(), "weights");
        } else if (precision == nn::WeightPrecision::kFloat16) {
            layer.weights.resize(dims[l], dims[l + 1]);
            r.halves(layer.weights.data(), layer.weights.size(), "weights");
        } else {
            layer.weights.resize(dims[l], dims[l + 1]);
            r.floats(layer.weights.data(), layer.weights.size(), "weights");
        }
        r.floats(layer.bias.data(), layer.bias.size(), "biases");
        mlp.layers.push_back(std::move(layer));
    }
    return mlp;
}

void put_normalizer(Writer& w, const nn::Normalizer& n) {
    w.u32(std::uint32_t(n.dims()));
    w.floats(n.mean.data(), n.mean.size());
    w.floats(n.stddev.data(), n.stddev.size());
}

nn::Normalizer get_normalizer(Reader& r) {
    const std::uint32_t d = r.bounded("normaliser size", kMaxWidth);
    nn::Normalizer n{RowVector(long(d)), RowVector(long(d))};
    r.floats(n.mean.data(), n.mean.size(), "normaliser means");
    r.floats(n.stddev.data(), n.stddev.size(), "normaliser deviations");
    return n;
}

void put_model(Writer& w, const nn::NetworkModel& m,
               nn::WeightPrecision precision = nn::WeightPrecision::kFloat32) {
    put_normalizer(w, m.input_norm);
    put_normalizer(w, m.output_norm);
    put_mlp(w, m.mlp, precision);
}

nn::NetworkModel get_model(Reader& r,
                           nn::WeightPrecision precision = nn::WeightPrecision::kFloat32) {
    nn::NetworkModel m;
    m.input_norm = get_normalizer(r);
    m.output_norm = get_normalizer(r);
    m.mlp = get_mlp(r, precision);
    return m;
}

void put_params(Writer& w, const nn::TrainParams& p) {
    w.u32(std::uint32_t(p.hidden_dims.size()));
    for (int d : p.hidden_dims) w.u32(std::uint32_t(d));
    w.i32(p.epochs);
    w.i32(p.batch_size);
    w.put(p.dropout_rate);
    w.put(p.input_dropout_rate);
    w.u32(std::uint32_t(p.inputs));
    w.u32(std::uint32_t(p.outputs));
    w.u32(std::uint32_t(p.goal_input));
    w.f64(p.hand_loss.position_weight);
    w.f64(p.hand_loss.rotation_weight);
    w.u32(std::uint32_t(p.hand_loss.from));
    w.u32(std::uint32_t(p.hand_loss.networks));
    w.u32(std::uint32_t(p.optimizer.kind));
    w.f64(p.optimizer.learning_rate);
    w.f64(p.optimizer.momentum);
    w.f64(p.optimizer.beta1);
    w.f64(p.optimizer.beta2);
    w.f64(p.optimizer.epsilon);
    w.u32(std::uint32_t(p.optimizer.schedule));
    w.i32(p.optimizer.step_epochs);
    w.f64(p.optimizer.step_factor);
    w.f64(p.optimizer.min_fraction);
    w.u32(std::uint32_t(p.init));
    w.i32(p.patience);
    w.f64(p.validation_fraction);
    w.put(p.seed);
    w.i32(p.threads);
}

nn::TrainParams get_params(Reader& r, std::uint32_t version) {
    nn::TrainParams p;
    p.hidden_dims.clear();
    const std::uint32_t n = r.bounded("hidden layer count", kMaxLayers);
    for (std::uint32_t i = 0; i < n && !r.failed(); ++i)
        p.hidden_dims.push_back(int(r.bounded("hidden layer width", kMaxWidth)));
    p.epochs = r.i32("epochs");
    p.batch_size = r.i32("batch size");
    p.dropout_rate = r.f32("dropout rate");
    p.input_dropout_rate = r.f32("input dropout rate");
    p.inputs = version >= 3 ? nn::TrainingInputs(r.bounded("training inputs", 1))
                            : nn::TrainingInputs::kGroundTruth;  // all there was before v3
    if (version >= 4) {  // before: whole poses, the world goal, the pose MSE alone
        p.outputs = nn::TrainingOutputs(r.bounded("training outputs", 1));
        p.goal_input = nn::GoalInput(r.bounded("goal input", 1));
        p.hand_loss.position_weight = r.f64("hand position weight");
        p.hand_loss.rotation_weight = r.f64("hand rotation weight");
    }
    if (version >= 5)  // before: the hand loss moved the root too
        p.hand_loss.from = nn::HandLossFrom(r.bounded("hand loss from", 2));
    if (version >= 7)  // before: the hand loss trained every network
        p.hand_loss.networks = int(r.bounded("hand loss networks", kNetworkCount));
    p.optimizer.kind = nn::OptimizerKind(r.bounded("optimizer", 2));
    p.optimizer.learning_rate = r.f64("learning rate");
    p.optimizer.momentum = r.f64("momentum");
    p.optimizer.beta1 = r.f64("beta1");
    p.optimizer.beta2 = r.f64("beta2");
    p.optimizer.epsilon = r.f64("epsilon");
    p.optimizer.schedule = nn::LearningRateSchedule(r.bounded("schedule", 2));
    p.optimizer.step_epochs = r.i32("step epochs");
    p.optimizer.step_factor = r.f64("step factor");
    p.optimizer.min_fraction = r.f64("min fraction");
    p.init = nn::WeightInit(r.bounded("weight init", 1));
    p.patience = r.i32("patience");
    p.validation_fraction = r.f64("validation fraction");
    p.seed = r.get<std::uint64_t>("seed");
    p.threads = r.i32("threads");
    if (!r.failed())
        if (Status s = p.validate(); !s.ok())
            r.fail(cat("training configuration: ", s.error().message));
    return p;
}

void put_dataset(Writer& w, const nn::DatasetIdentity& d) {
    w.put(d.hash);
    w.i64(d.motions);
    w.i64(d.training_motions);
    w.i64(d.validation_motions);
    w.str(d.label);
    w.u32(std::uint32_t(d.validation_rows.size()));
    for (long row : d.validation_rows) w.u32(std::uint32_t(row));
}

nn::DatasetIdentity get_dataset(Reader& r, std::uint32_t version) {
    nn::DatasetIdentity d;
    d.hash = r.get<std::uint64_t>("dataset hash");
    d.motions = r.i64("dataset motions");
    d.training_motions = r.i64("training motions");
    d.validation_motions = r.i64("validation motions");
    d.label = r.str("dataset label");
    if (version < 2) return d;
    const std::uint32_t n = r.bounded("validation row count", kMaxRows);
    if (!r.failed() && std::size_t(n) * 4 > r.remaining()) {
        r.fail(cat("is truncated: ", n, " validation rows need ", std::size_t(n) * 4, " bytes, ",
                   r.remaining(), " left"));
        return d;
    }
    d.validation_rows.resize(n);
    for (std::uint32_t i = 0; i < n && !r.failed(); ++i)
        d.validation_rows[i] = long(r.u32("validation row"));
    if (!r.failed() && n > 0)
        if (auto split = nn::explicit_split(d.motions, d.validation_rows); !split)
            r.fail(cat("dataset split: ", split.error().message));
    return d;
}

// --- framing ----------------------------------------------------------------

std::string frame(const char (&magic)[8], const std::string& payload) {
    Writer w;
    w.out.append(magic, 8);
    w.u32(kModelFileVersion);
    w.u32(0);
    w.put<std::uint64_t>(payload.size());
    w.out += payload;
    w.put<std::uint64_t>(fnv1a(w.out));
    return w.out;
}

struct Payload {
    std::string_view bytes;
    std::uint32_t version = 0;
};

// The payload of a file after checking magic, version, size and checksum.
Result<Payload> unframe(std::string_view bytes, std::string_view name, const char (&magic)[8],
                        std::string_view kind) {
    if (bytes.size() < 8)
        return corrupt_error(
            cat(name, ": is truncated or not a reachdb ", kind, " (", bytes.size(), " bytes)"));
    const bool is_model = std::memcmp(bytes.data(), kModelMagic, 8) == 0;
    const bool is_checkpoint = std::memcmp(bytes.data(), kCheckpointMagic, 8) == 0;
    if (std::memcmp(bytes.data(), magic, 8) != 0) {
        if (is_model || is_checkpoint)
            return Error{cat(name, ": is a reachdb network ",
                             is_model ? "model" : "training checkpoint", ", not a ", kind)};
        return corrupt_error(cat(name, ": is not a reachdb ", kind, " (bad magic number)"));
    }
    if (bytes.size() < kHeaderBytes + kChecksumBytes)
        return corrupt_error(cat(name, ": is truncated: ", bytes.size(),
                                 " bytes, the header alone is ", kHeaderBytes + kChecksumBytes));
    Reader r(bytes.substr(8), name);
    const std::uint32_t version = r.u32("version");
    const std::uint32_t reserved = r.u32("reserved");
    const std::uint64_t payload = r.get<std::uint64_t>("payload size");
    if (version < kOldestModelFileVersion || version > kModelFileVersion)
        return unsupported_error(cat(name, ": is ", kind, " file version ", version,
                                     ": this build reads versions ", kOldestModelFileVersion,
                                     " to ", kModelFileVersion));
    // Every version so far writes 0 here (found by tests/fuzz/model_fuzz:
    // ignoring it let two different files decode to the same model).
    if (reserved != 0)
        return corrupt_error(
            cat(name, ": has ", reserved, " in the reserved header field: valid is 0"));
    const std::uint64_t expected = kHeaderBytes + payload + kChecksumBytes;
    if (bytes.size() < expected)
        return corrupt_error(cat(name, ": is truncated: ", bytes.size(), " bytes of ", expected));
    if (bytes.size() > expected)
        return corrupt_error(
            cat(name, ": has ", bytes.size() - expected, " bytes after the checksum"));
    std::uint64_t stored;
    std::memcpy(&stored, bytes.data() + kHeaderBytes + payload, 8);
    if (stored != fnv1a(bytes.substr(0, kHeaderBytes + payload)))
        return corrupt_error(cat(name, ": is corrupt (checksum mismatch)"));
    return Payload{bytes.substr(kHeaderBytes, payload), version};
}

Result<std::string> read_file(const std::filesystem::path& path) {
    // A folder opens as a stream and throws on the first read (libstdc++).
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        return Error{cat(path, " is a folder: valid is a network model file (.rdbn)")};
    std::ifstream in(path, std::ios::binary);
    if (!in) return io_error(cat("cannot open ", path, ": no such file or not readable"));
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return io_error(cat("cannot read ", path));
    return bytes;
}

Status finish_reading(const Reader& r, std::string_view name) {
    if (r.failed()) return corrupt_error(r.error());
    if (r.remaining() != 0)
        return corrupt_error(
            cat(name, ": has ", r.remaining(), " unread payload bytes (mismatched layout)"));
    return {};
}

void put_trainer_state(Writer& w, const nn::TrainerState& s) {
    put_model(w, s.model);
    put_model(w, s.best);
    w.u8(!s.optimizer.first.layers.empty());
    if (!s.optimizer.first.layers.empty()) put_mlp(w, s.optimizer.first);
    w.u8(!s.optimizer.second.layers.empty());
    if (!s.optimizer.second.layers.empty()) put_mlp(w, s.optimizer.second);
    w.i64(s.optimizer.steps);
    w.i32(s.epochs_done);
    w.i32(s.best_epoch);
    w.i32(s.epochs_since_best);
    w.f64(s.best_validation_loss);
    w.u8(s.finished);
    w.u8(s.early_stopped);
    w.u32(std::uint32_t(s.history.size()));
    for (const nn::EpochRecord& e : s.history) {
        w.f64(e.train_loss);
        w.f64(e.validation_loss);
        w.f64(e.learning_rate);
    }
}

nn::TrainerState get_trainer_state(Reader& r) {
    nn::TrainerState s;
    s.model = get_model(r);
    s.best = get_model(r);
    if (r.u8("momentum flag")) s.optimizer.first = get_mlp(r);
    if (r.u8("moment flag")) s.optimizer.second = get_mlp(r);
    s.optimizer.steps = r.i64("optimizer steps");
    s.epochs_done = r.i32("epochs done");
    s.best_epoch = r.i32("best epoch");
    s.epochs_since_best = r.i32("epochs since best");
    s.best_validation_loss = r.f64("best validation loss");
    s.finished = r.u8("finished flag");
    s.early_stopped = r.u8("early-stop flag");
    const std::uint32_t n = r.bounded("history length", kMaxHistory);
    for (std::uint32_t i = 0; i < n && !r.failed(); ++i) {
        nn::EpochRecord e;
        e.train_loss = r.f64("history");
        e.validation_loss = r.f64("history");
        e.learning_rate = r.f64("history");
        s.history.push_back(e);
    }
    return s;
}

// A model or a checkpoint network whose dims differ from the TrainParams or this build.
Status check_network_shape(const nn::NetworkModel& m, const nn::TrainParams& p, int i,
                           std::string_view name) {
    std::vector<int> expected{kInputDims};
    expected.insert(expected.end(), p.hidden_dims.begin(), p.hidden_dims.end());
    expected.push_back(kPoseDims);
    if (m.mlp.dims() != expected)
        return corrupt_error(cat(name, ": network ", i, " has ", m.mlp.layers.size(),
                                 " layers not matching its configuration (", kInputDims,
                                 " inputs, ", p.hidden_dims.size(), " hidden layers, ", kPoseDims,
                                 " outputs)"));
    if (m.input_norm.dims() != kInputDims || m.output_norm.dims() != kPoseDims)
        return corrupt_error(cat(name, ": network ", i, " normalisers have ", m.input_norm.dims(),
                                 " and ", m.output_norm.dims(), " dims: valid is ", kInputDims,
                                 " and ", kPoseDims));
    return {};
}
}  // namespace

std::string encode_model(const nn::NetworkChain& chain) {
    Writer w;
    w.u32(std::uint32_t(kInputDims));
    w.u32(std::uint32_t(kPoseDims));
    w.u32(std::uint32_t(chain.networks.size()));
    put_params(w, chain.params);
    put_dataset(w, chain.dataset);
    w.u32(std::uint32_t(chain.weights));
    for (std::size_t i = 0; i < chain.networks.size(); ++i) {
        const nn::NetworkMetrics& m = chain.metrics[i];
        w.f64(m.train_loss);
        w.f64(m.validation_loss);
        w.i32(m.best_epoch);
        w.i32(m.epochs_run);
        w.u8(m.early_stopped);
        put_model(w, chain.networks[i], chain.weights);
    }
    return frame(kModelMagic, w.out);
}

Result<nn::NetworkChain> decode_model(std::string_view bytes, std::string_view name) {
    REACHDB_ASSIGN_OR_RETURN(auto payload, unframe(bytes, name, kModelMagic, "network model"));
    Reader r(payload.bytes, name);
    const std::uint32_t inputs = r.u32("input size"), outputs = r.u32("output size");
    const std::uint32_t networks = r.bounded("network count", kMaxNetworks);
    if (!r.failed() && (inputs != kInputDims || outputs != kPoseDims || networks != kNetworkCount))
        return unsupported_error(cat(name, ": is a chain of ", networks, " networks of ", inputs,
                                     " -> ", outputs, ": this build uses ", kNetworkCount, " of ",
                                     kInputDims, " -> ", kPoseDims));
    nn::NetworkChain chain;
    chain.params = get_params(r, payload.version);
    chain.dataset = get_dataset(r, payload.version);
    if (payload.version >= 6)  // before: float32 weights
        chain.weights = nn::WeightPrecision(r.bounded("weight precision", 1));
    for (std::uint32_t i = 0; i < networks && !r.failed(); ++i) {
        nn::NetworkMetrics m;
        m.train_loss = r.f64("train loss");
        m.validation_loss = r.f64("validation loss");
        m.best_epoch = r.i32("best epoch");
        m.epochs_run = r.i32("epochs run");
        m.early_stopped = r.u8("early-stop flag");
        chain.metrics.push_back(m);
        chain.networks.push_back(get_model(r, chain.weights));
        if (!r.failed())
            REACHDB_TRY(check_network_shape(chain.networks.back(), chain.params, int(i), name));
    }
    REACHDB_TRY(finish_reading(r, name));
    if (Status s = chain.validate(); !s.ok())
        return corrupt_error(cat(name, ": ", s.error().message));
    return chain;
}

Status save_model(const std::filesystem::path& path, const nn::NetworkChain& chain) {
    REACHDB_TRY(chain.validate());
    return write_file_atomic(path, encode_model(chain));
}

Result<nn::NetworkChain> load_model(const std::filesystem::path& path) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, read_file(path));
    return decode_model(bytes, path.string());
}

std::string encode_checkpoint(const nn::ChainTrainingState& s) {
    Writer w;
    put_params(w, s.params);
    put_dataset(w, s.dataset);
    w.i32(s.current);
    w.u32(std::uint32_t(s.networks.size()));
    for (const nn::TrainerState& t : s.networks) put_trainer_state(w, t);
    return frame(kCheckpointMagic, w.out);
}

Result<nn::ChainTrainingState> decode_checkpoint(std::string_view bytes, std::string_view name) {
    REACHDB_ASSIGN_OR_RETURN(auto payload,
                             unframe(bytes, name, kCheckpointMagic, "training checkpoint"));
    Reader r(payload.bytes, name);
    nn::ChainTrainingState s;
    s.params = get_params(r, payload.version);
    s.dataset = get_dataset(r, payload.version);
    s.current = r.i32("current network");
    const std::uint32_t n = r.bounded("network count", kNetworkCount);
    if (!r.failed() && (s.current < 0 || s.current > kNetworkCount ||
                        long(n) < std::min<long>(s.current + 1, kNetworkCount)))
        return corrupt_error(cat(name, ": is at network ", s.current, " with ", n,
                                 " started: valid is 0 to ", kNetworkCount));
    for (std::uint32_t i = 0; i < n && !r.failed(); ++i) {
        s.networks.push_back(get_trainer_state(r));
        if (r.failed()) break;
        REACHDB_TRY(check_network_shape(s.networks.back().model, s.params, int(i), name));
        REACHDB_TRY(check_network_shape(s.networks.back().best, s.params, int(i), name));
    }
    REACHDB_TRY(finish_reading(r, name));
    return s;
}

Status save_checkpoint(const std::filesystem::path& path, const nn::ChainTrainingState& state) {
    return write_file_atomic(path, encode_checkpoint(state));
}

Result<nn::ChainTrainingState> load_checkpoint(const std::filesystem::path& path) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, read_file(path));
    return decode_checkpoint(bytes, path.string());
}

}  // namespace reachdb
