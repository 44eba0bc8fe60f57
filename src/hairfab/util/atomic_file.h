// Writing files so that a failure never costs the user their old file.
//
// Every writer in hairfab goes through here: the bytes go to a temporary file
// beside the target (same folder, so the final rename stays on one file
// system), which is written completely and closed (checked) and only then
// renamed over the target. rename(2) replaces a file atomically, so at every
// instant the target holds either the complete old contents or the complete
// new ones, never half a file; a write that fails (an exception, a full
// disk) removes its temporary and leaves the target untouched. A crash of
// the process (kill -9) can leave a stray temporary (".NAME.tmp-XXXXXX.EXT")
// behind, never a truncated target.
//
// Power loss: by default the temporary is not fsync'ed before the rename. On
// ext4 (Debian's default; auto_da_alloc) and btrfs a rename over an existing
// file already orders the new data before the rename, and an fsync costs
// more than the write itself here (2 MB strand file: 1.3 ms to format and
// write, +3 ms for the fsync). set_durable_writes(true), or
// HAIRFAB_DURABLE_WRITES=1 in the environment, fsyncs every file before its
// rename, for file systems without that ordering (XFS, ext4 without
// auto_da_alloc).
//
// The temporary keeps the target's extension at its end (e.g.
// ".hair.png.tmp-a1b2c3.png") so that libraries which choose an encoder from
// the file name (OpenCV's imwrite) pick the right one. A target that already
// exists keeps its permission bits. Targets that exist but are not regular
// files (/dev/null, a FIFO) cannot be replaced by a rename and are written in
// place. A symbolic link is followed: the file it points to is replaced.
//
// Thread safety: concurrent writes to different targets are safe; concurrent
// writes to one target each succeed atomically, the last rename wins.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace hairfab {

// Calls write(temp) with the path of a fresh, empty temporary file beside
// `target`; write fills it (it may truncate and rewrite it) and reports
// failure by throwing. Then the temporary is flushed to disk and renamed onto
// target. Any exception from write, or a failed flush or rename, removes the
// temporary and propagates; target is then untouched. Throws
// hairfab::IoError naming target when its folder does not exist, target is a
// folder, or the temporary cannot be created, flushed or renamed.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& temp)>& write);

// write_file_atomically for bytes already in memory (every text and binary
// format of hairfab formats into a string first). Throws hairfab::IoError
// naming target on any failure (missing folder, no permission, disk full).
void write_bytes_atomically(const std::filesystem::path& target, std::string_view bytes);

// Whether every write fsyncs its temporary before the rename (see above);
// process-wide, thread safe. The default is HAIRFAB_DURABLE_WRITES (unset:
// false).
void set_durable_writes(bool durable);
bool durable_writes();

}  // namespace hairfab
