#pragma once
// Where something came from in an input file, for error messages ("file:line:column").

#include <stdexcept>
#include <string>

namespace qpath {

//! A position in an input file. Lines and columns count from 1; 0 means unknown.
struct SourceLocation {
  std::string file;  //!< file name as given by the user ("-" or "<stdin>" for standard input)
  int line = 0;      //!< [1, ...], 0 if unknown
  int column = 0;    //!< [1, ...], 0 if unknown

  //! "file:line:column" (or fewer parts when they are unknown).
  std::string str() const;
};

//! Bad user input (script, vehicle, CSV, flags). The tools print what() and exit with code 2.
class InputError : public std::runtime_error {
 public:
  //! An error at a location: what() is "file:line:column: message".
  InputError(const SourceLocation& where, const std::string& message);
  //! An error without a location in a file.
  explicit InputError(const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace qpath
