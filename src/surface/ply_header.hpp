#pragma once
// A PLY file's header, checked before assimp reads the file: assimp 5.2 loops forever on a
// header without end_header (found by fuzzing the importers), and sizes its arrays by the
// header's element counts before it reads them.
#include <cstdint>
#include <string>
#include <string_view>

namespace rj {

// Whether bytes start as a PLY file does ("ply" on the first line), whatever the extension:
// assimp recognises PLY by its content too.
bool looks_like_ply(std::string_view bytes);

// Checks the header at the start of bytes, of a file of file_size bytes in all. Throws
// std::runtime_error with one line naming `what` and the problem: no format line, a line that
// is not comment/obj_info/element/property, a property before any element or of an unknown
// type, no end_header, or an element count larger than the bytes after the header can hold.
void check_ply_header(std::string_view bytes, uint64_t file_size, const std::string& what);

} // namespace rj
