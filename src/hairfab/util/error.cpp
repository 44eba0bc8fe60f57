#include "hairfab/util/error.h"

namespace hairfab {
namespace {

std::string format_io_message(const std::string& path, const std::string& reason,
                              const IoError::Location& where) {
  std::string msg = path;
  if (where.line) msg += ":" + std::to_string(*where.line);
  if (where.byte_offset) msg += " (byte " + std::to_string(*where.byte_offset) + ")";
  msg += ": " + reason;
  return msg;
}

}  // namespace

IoError::IoError(const std::string& path, const std::string& reason, Location where)
    : Error(format_io_message(path, reason, where)), path_(path), reason_(reason), where_(where) {}

}  // namespace hairfab
