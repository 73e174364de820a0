#include "db/imported_clip.hpp"

#include "core/text.hpp"
#include "db/motion_store.hpp"
#include "db/sha256.hpp"

namespace reachdb::db {

Result<std::vector<int64_t>> import_clips(Library& library, std::span<const ImportedClip> clips) {
    auto txn = WriteTransaction::begin(library);
    if (!txn) return txn.error();
    const std::string created_at = utc_timestamp();
    std::vector<int64_t> ids;
    for (const ImportedClip& clip : clips) {
        auto fail = [&](const Error& e) {
            return Error{cat(clip.file.file_name, ": ", e.message)};
        };
        if (clip.file.format != "bvh")
            return fail(Error{cat("format '", clip.file.format, "' is unknown: valid is bvh")});
        auto skeleton_id = add_skeleton(library, clip.skeleton);
        if (!skeleton_id) return fail(skeleton_id.error());
        MotionRecord r;
        r.motion.source = MotionSource::kImported;
        r.motion.fps = clip.fps;
        r.motion.duration_s = clip.duration_s;
        r.skeleton_id = *skeleton_id;
        r.frame_dims = clip.channel_count;
        r.raw_frames = clip.channel_values;
        r.tags = clip.tags;
        auto id = insert_motion(library, r, created_at);
        if (!id) return fail(id.error());
        REACHDB_ASSIGN_OR_RETURN(Statement * ins,
                                 library.cached("INSERT INTO imported_files (motion_id, file_name, "
                                                "format, sha256, bytes) VALUES (?1, "
                                                "?2, ?3, ?4, ?5)"));
        Statement& s = *ins;
        s.bind(1, *id);
        s.bind(2, clip.file.file_name);
        s.bind(3, clip.file.format);
        s.bind(4, sha256_hex(clip.file.bytes));
        s.bind_blob_static(5, std::span(reinterpret_cast<const uint8_t*>(clip.file.bytes.data()),
                                        clip.file.bytes.size()));
        if (auto st = s.run(); !st) return fail(st.error());
        ids.push_back(*id);
    }
    REACHDB_TRY(txn->commit());
    return ids;
}

Result<std::optional<int64_t>> find_imported(Library& library, const std::string& bytes) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement * stmt,
        library.cached(
            "SELECT motion_id FROM imported_files WHERE sha256 = ?1 ORDER BY motion_id LIMIT 1"));
    stmt->bind(1, sha256_hex(bytes));
    return stmt->first_int();
}

Result<ImportedFile> read_imported_file(Library& library, int64_t motion_id) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement * stmt,
        library.cached(
            "SELECT file_name, format, sha256, bytes FROM imported_files WHERE motion_id = ?1"));
    Statement& s = *stmt;
    s.bind(1, motion_id);
    REACHDB_ASSIGN_OR_RETURN(const bool row, s.step());
    if (!row)
        return Error{cat("motion ", motion_id, " is not an imported clip (no original file)")};
    ImportedFile f;
    f.file_name = s.column_text(0);
    f.format = s.column_text(1);
    const std::string sha = s.column_text(2);
    const auto blob = s.column_blob(3);
    f.bytes.assign(reinterpret_cast<const char*>(blob.data()), blob.size());
    s.reset();
    if (sha256_hex(f.bytes) != sha)
        return Error{cat("motion ", motion_id, ": the stored file '", f.file_name,
                         "' does not match its SHA-256")};
    return f;
}

}  // namespace reachdb::db
