#pragma once

#include <string>

namespace covariant {

// Every output is written to a temporary sibling and renamed into place, so readers never see a
// partial file and a failure leaves an existing file untouched. Two kinds of target need care:
// - a symbolic link is followed (through chains of links) to the file it names: the rename
//   replaces that file and the link stays;
// - a target that exists and is not a regular file (a device such as /dev/full, a pipe, a socket)
//   is never renamed over: that would replace the device node. Nor is anything reached through
//   a descriptor link (/dev/stdout, /dev/fd/N), which may be the file a shell redirected stdout
//   to. Text outputs are appended straight into such targets; images refuse them.

// Throws InputError (exit 2) unless `path` names a file that can be created in an existing,
// writable folder, or, with `streamAllowed`, a device, pipe or descriptor to write into.
void checkWritableTarget(const std::string& path, bool streamAllowed = false);

// A fresh name in the folder of the file `path` names, hidden, keeping the extension (formats
// go by it).
std::string temporarySibling(const std::string& path);

// Moves a finished temporary file onto the file `path` names in one rename; removes it on
// failure.
void commitTemporary(const std::string& temporary, const std::string& path);

// Writes `bytes` to `path`: through a temporary sibling and a rename, or appended straight into
// a device, pipe or descriptor.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace covariant
