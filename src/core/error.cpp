#include "odibr/error.h"

#include <utility>

namespace odibr {
namespace {

std::string describe(const std::string& file, const std::string& field, const std::string& value,
                     const std::string& reason) {
    std::string message = file.empty() ? std::string("<input>") : file;
    if (!field.empty()) message += ": " + field;
    if (!value.empty()) message += " = " + value;
    return message + ": " + reason;
}

}  // namespace

Error::Error(std::string file, std::string field, std::string value, const std::string& reason)
    : std::runtime_error(describe(file, field, value, reason)),
      m_file(std::move(file)),
      m_field(std::move(field)),
      m_value(std::move(value)),
      m_reason(reason) {}

}  // namespace odibr
