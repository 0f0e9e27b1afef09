#pragma once
// A mesh file's header, checked before assimp 5.2.5 reads it: refuses what assimp would not
// return on, and element counts the file's size cannot hold (assimp allocates by the header's
// count first: a 309-byte OFF claiming 4e9 faces made it allocate 16 GB for a minute).
//   PLY: the header's grammar, line by line, and each element's count times its least size
//        (binary: its scalar properties and list counts; ASCII: one digit and a separator per
//        property) against the bytes after end_header;
//   OFF: the vertex and face counts times their least text size (two bytes per number) against
//        the bytes after the counts;
//   STL: a binary STL's triangle count against the file size, which must be 84 + 50 n bytes;
//   Collada (.dae): the index lists <p>, <vcount> and <v> hold integers only (one stray
//        byte in a list made assimp allocate 2.4 GB for a 17 KB file);
//   GLB: the header's length and the JSON chunk's against the file size (a 26-byte GLB made
//        assimp allocate 3.5 GB).
// PLY and OFF are recognised by their extension or their signature, STL and Collada by their
// extension, GLB by its signature ("glTF").

#include <cstdint>
#include <string>

namespace hoverguard {

// Throws MeshImportError (mesh_import.h), "<file>: <reason>", naming the count and the sizes.
void CheckMeshHeader(const std::string& file, std::uintmax_t file_size);

}  // namespace hoverguard
