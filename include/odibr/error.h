#pragma once
// One exception type for bad input: it names the file, the field (or camera) and the value,
// so that the command line can print one line that tells the user what to fix.

#include <stdexcept>
#include <string>

namespace odibr {

class Error : public std::runtime_error {
  public:
    // file: the input file (or folder) at fault; field: the key, camera or option;
    // value: the offending value as text; reason: what is wrong with it.
    Error(std::string file, std::string field, std::string value, const std::string& reason);

    [[nodiscard]] const std::string& file() const { return m_file; }
    [[nodiscard]] const std::string& field() const { return m_field; }
    [[nodiscard]] const std::string& value() const { return m_value; }
    [[nodiscard]] const std::string& reason() const { return m_reason; }

  private:
    std::string m_file;
    std::string m_field;
    std::string m_value;
    std::string m_reason;
};

}  // namespace odibr
