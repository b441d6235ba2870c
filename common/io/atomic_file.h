// Whole-file writes that either land completely or not at all.
//
// The content goes to a temporary file in the destination's folder, which is
// then renamed over the destination. rename() within one file system is
// atomic, so a reader (ParaView polling a series, a script tailing a run)
// sees the old file or the new one, never a torn one, and a run stopped in the
// middle of a write leaves no partial file behind. This protects against the
// process stopping, not against a power cut (no fsync: frames are written
// often, and a lost frame is cheap).
#pragma once

#include <string>
#include <string_view>

namespace cosim::io {

// Writes content to path atomically. On failure returns false, removes the
// temporary file and, if error is given, says why (naming the path).
bool write_file_atomic(const std::string& path, std::string_view content,
                       std::string* error = nullptr);

// The temporary name used for path: unique per process and call, in the same
// folder so that the final rename never crosses file systems.
std::string temporary_path_for(const std::string& path);

}  // namespace cosim::io
