// ref/scene/gltf_files.h: the files a glTF names, and how tinygltf reads them (docs/robustness.md
// "Inputs", docs/scene.md "Limits").
//
// A buffer's or image's uri is checked on the raw JSON, before tinygltf sees it: a data: URI no
// larger than its limit, or a file inside the asset's own folder (after percent-decoding, "..",
// and symbolic links; anywhere with --allow-outside-uris) that is a regular file within its size
// limit; never a URL of another scheme, never a bad percent escape. A refusal names the field:
//   "a.gltf: /buffers/0/uri: "." names /assets: cannot read: not a regular file (a directory)".
// tinygltf then reads those files through fileCallbacks (ref/io/input_file.h's readInputFile: a
// path swapped for a FIFO or a device since the check is still refused, and nothing blocks).
// A buffer's file may be longer than its byteLength (glTF: byteLength is the buffer's length):
// only the first byteLength bytes are kept.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace ohref::ref::gltf {

// What fileCallbacks needs between the check of the uris and tinygltf's reads.
struct ExternalFiles {
    // By (device, inode): the bytes to keep of that file (a buffer's byteLength), or UINT64_MAX.
    std::map<std::pair<std::uint64_t, std::uint64_t>, std::uint64_t> keep;
    std::string error;  // the first refused read, "<file>: <path>: cannot read: ..."
    std::string file;   // the glTF
};

// Checks one uri of `file` (`place` is "<file>: /buffers/N/uri"); `byteLength` is the buffer's
// (UINT64_MAX for an image). Records the file it names in `files`. Throws InputError.
void checkUri(const std::string& file, const std::string& uri, const std::string& place, std::uint64_t byteLength,
              ExternalFiles& files);

// tinygltf's file access: FileExists is true for anything stat(2) finds (ReadWholeFile then says
// what it is), ExpandFilePath leaves the path as it is (no ~ or $VAR expansion), ReadWholeFile
// reads through readInputFile and stores a refusal in `files->error`.
tinygltf::FsCallbacks fileCallbacks(ExternalFiles* files);

}  // namespace ohref::ref::gltf
