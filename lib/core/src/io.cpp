#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <zlib.h>

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

namespace beyond {

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), "", "file not found");
  if (fs::is_directory(path, ec)) throw InputError(path.string(), "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "read error");
  return ss.str();
}

static bool is_gzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string gzip_decompress(const std::string& bytes, const std::string& name_for_errors) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw Error("zlib: inflateInit2 failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  std::string out;
  char buf[1 << 16];
  int ret = Z_OK;
  while (ret != Z_STREAM_END) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    ret = inflate(&zs, Z_NO_FLUSH);
    if (ret != Z_OK && ret != Z_STREAM_END) {
      inflateEnd(&zs);
      throw InputError(
          name_for_errors, "",
          "corrupt gzip data (" + std::string(zs.msg ? zs.msg : "inflate error") + ")");
    }
    out.append(buf, sizeof(buf) - zs.avail_out);
    if (ret != Z_STREAM_END && zs.avail_in == 0 && zs.avail_out != 0) {
      inflateEnd(&zs);
      throw InputError(name_for_errors, "", "truncated gzip data");
    }
  }
  inflateEnd(&zs);
  return out;
}

std::string gzip_compress(const std::string& bytes, int level) {
  z_stream zs{};
  // windowBits 15 + 16: gzip wrapper with a default header (mtime 0, no name).
  if (deflateInit2(&zs, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error("zlib: deflateInit2 failed");
  gz_header header{};
  header.os = 255;  // "unknown": identical bytes on every OS
  deflateSetHeader(&zs, &header);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  std::string out;
  char buf[1 << 16];
  int ret;
  do {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    ret = deflate(&zs, Z_FINISH);
    out.append(buf, sizeof(buf) - zs.avail_out);
  } while (ret == Z_OK);
  deflateEnd(&zs);
  if (ret != Z_STREAM_END) throw Error("zlib: deflate failed");
  return out;
}

std::string read_maybe_gz(const fs::path& path) {
  std::string bytes = read_file(path);
  if (is_gzip(bytes)) return gzip_decompress(bytes, path.string());
  if (path.extension() == ".gz") throw InputError(path.string(), "", "not gzip data");
  return bytes;
}

void write_file_atomic(const fs::path& path, const std::string& bytes) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throw Error(path.string() + ": cannot create folder: " + ec.message());
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path.string() + ": cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw Error(path.string() + ": write failed");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw Error(path.string() + ": cannot rename into place: " + ec.message());
  }
}

template <class J>
static J parse_json(const fs::path& path) {
  const std::string text = read_maybe_gz(path);
  try {
    return J::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond double (1e999).
    throw InputError(path.string(), "", std::string("invalid JSON (") + e.what() + ")");
  }
}

json read_json(const fs::path& path) {
  return parse_json<json>(path);
}
ordered_json read_ordered_json(const fs::path& path) {
  return parse_json<ordered_json>(path);
}

template <class J>
static void dump_json(const fs::path& path, const J& j, int indent) {
  std::string text = j.dump(indent, ' ', false, nlohmann::json::error_handler_t::strict);
  if (indent >= 0) text += '\n';
  if (path.extension() == ".gz") text = gzip_compress(text);
  write_file_atomic(path, text);
}

void write_json(const fs::path& path, const json& j, int indent) {
  dump_json(path, j, indent);
}
void write_json(const fs::path& path, const ordered_json& j, int indent) {
  dump_json(path, j, indent);
}

}  // namespace beyond
