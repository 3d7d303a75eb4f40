// Files written so that a reader never sees half of one: every output of sfx goes through here.
#pragma once

#include <cstddef>
#include <string>

namespace sfx {

// Unless `path` already holds exactly `content`: writes a temporary next to it, then renames it.
// A symbolic link stays a link: the file it points to is replaced. A device, FIFO or socket (e.g.
// /dev/stdout) is written into, not replaced; a folder is an error.
void write_file_atomic(const std::string& path, const std::string& content);

// Removes the `<file>.tmp.<pid>` files a killed run left behind in `dir` (recursively), so an
// interrupted run leaves nothing half-written once it is rerun. Returns how many were removed.
std::size_t remove_stale_temporaries(const std::string& dir);

}  // namespace sfx
