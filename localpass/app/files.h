// localpass/app/files.h — the checks every `nusselt` subcommand makes on the files it reads and
// writes, so that each path mistake at the command line is one clear nusselt::Error kBadFile
// "PATH: reason" (exit status 1) before any work is done, never a stream error or a crash.
//
// Reading: CheckReadableFile before handing a path to a reader that would open it itself
// (scene::LoadScene reports its own files, scene/load.h); ReadWholeFile where the command parses
// the bytes (points, solutions).
//
// Writing: CheckOutputDir for an output folder or the folder of an output prefix and
// CheckOutputFile for each output before the work, then WriteFileAtomically (or the library's
// own atomic writer, localpass/image.h, for the renderer's files), so that a failure (a full
// disk, an error half way through an image) never leaves a partial file under the final name. The
// policy for existing outputs, the same in every subcommand: a regular file (or a symbolic link) of
// the name being written is replaced; anything else there (a folder, a device, a FIFO) is an error
// and is left alone. Files are created with mode 0666 less the umask.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace nusselt::app {

// Throws nusselt::Error kBadFile unless `path` can be opened for reading as a file. `what` names
// the file's role in the messages ("an OBJ file", "a points file"):
//   "PATH: no such file"                           (and "no such folder 'D'" for a missing parent)
//   "PATH: is a folder, not WHAT"
//   "PATH: cannot open (Permission denied)"        (the system's reason)
// A FIFO or a character device that opens (`--points <(generate)`, /dev/stdin) is accepted.
void CheckReadableFile(const std::string& path, std::string_view what);

// The whole content of `path` after CheckReadableFile; "PATH: read error (REASON)" when reading
// fails part way.
std::string ReadWholeFile(const std::string& path, std::string_view what);

// Makes sure `dir` is a folder this process can create files in, creating it and its missing
// parents. Throws nusselt::Error kBadFile:
//   "DIR: is a file, not a folder"                            (also for a file among its parents)
//   "DIR: cannot create the folder (REASON)"
//   "DIR: cannot write into the folder (REASON)"
// The empty string means the current folder.
void CheckOutputDir(const std::string& dir);

// Throws nusselt::Error kBadFile when `path` is something the policy above leaves alone:
// "PATH: is a folder, not replaced" / "PATH: is not a regular file, not replaced", and
// "PATH: names no file (it ends in a folder)" for "out/". A missing `path` or a regular file is
// fine. For commands that write through another writer (localpass/image.h writes the renderer's
// files atomically itself): call it for each output before the work.
void CheckOutputFile(const std::string& path);

// Writes `path` whole or not at all: CheckOutputFile, then `write` is called with the name of a
// new, empty temporary file in the same folder (".NAME.nusselt-PID-K.tmp", hidden) and must fill
// it, throwing on failure (with a message naming `path`); the temporary then replaces `path` by
// rename(2), which is atomic. When `write` throws, the temporary is removed and the exception
// propagates; `path` is untouched. Throws nusselt::Error kBadFile "PATH: cannot write (REASON)"
// when the temporary cannot be created or renamed. The folder must exist (CheckOutputDir). A
// process killed during `write` can leave the hidden temporary behind, never a partial `path`.
void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temp)>& write);

}  // namespace nusselt::app
