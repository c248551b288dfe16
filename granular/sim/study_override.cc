#include "granular/sim/study_override.h"

#include <cctype>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/io/tokenizer.h"
#include "google/protobuf/text_format.h"
#include "granular/common/status_macros.h"

namespace granular {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

struct Segment {
  std::string field;
  std::optional<std::string> selector;  // the text inside [...]
};

// The parser's messages for a one-value parse carry no useful line or column: keep the text.
class ValueErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int, google::protobuf::io::ColumnNumber, const std::string& message) override {
    if (!text_.empty()) text_ += "; ";
    text_ += message;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

absl::StatusOr<std::vector<Segment>> SplitPath(const std::string& path) {
  std::vector<Segment> segments;
  size_t at = 0;
  while (true) {
    Segment segment;
    while (at < path.size() && path[at] != '.' && path[at] != '[') segment.field += path[at++];
    if (segment.field.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "override path '", path, "': empty field name at character ", at + 1,
          " (write field names joined by '.', e.g. contact.default_pair.sliding_friction)"));
    }
    if (at < path.size() && path[at] == '[') {
      const size_t close = path.find(']', at);
      if (close == std::string::npos || close == at + 1) {
        return absl::InvalidArgumentError(absl::StrCat(
            "override path '", path, "': '[' after '", segment.field,
            "' needs an index or a name and a closing ']'"));
      }
      segment.selector = path.substr(at + 1, close - at - 1);
      at = close + 1;
    }
    segments.push_back(std::move(segment));
    if (at == path.size()) return segments;
    if (path[at] != '.') {
      return absl::InvalidArgumentError(absl::StrCat("override path '", path,
                                                     "': expected '.' or the end at character ",
                                                     at + 1, ", got '", path.substr(at, 1), "'"));
    }
    ++at;
  }
}

std::string FieldNames(const Descriptor& type) {
  std::vector<std::string> names;
  for (int i = 0; i < type.field_count(); ++i) names.push_back(type.field(i)->name());
  return absl::StrJoin(names, ", ");
}

bool IsIndex(const std::string& text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// The element of a repeated message field picked by index or by its `name`.
absl::StatusOr<Message*> SelectElement(Message& parent, const FieldDescriptor& field,
                                       const std::string& selector, const std::string& where) {
  const Reflection& reflection = *parent.GetReflection();
  const int size = reflection.FieldSize(parent, &field);
  if (IsIndex(selector)) {
    int64_t index = 0;
    if (!absl::SimpleAtoi(selector, &index) || index >= size) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": index ", selector, " is outside [0, ", size, ") (", field.name(), " has ", size,
          " element", size == 1 ? "" : "s", ")"));
    }
    return reflection.MutableRepeatedMessage(&parent, &field, static_cast<int>(index));
  }
  const FieldDescriptor* name = field.message_type()->FindFieldByName("name");
  if (name == nullptr || name->type() != FieldDescriptor::TYPE_STRING || name->is_repeated()) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": '", selector, "' is not an index, and ", field.message_type()->name(),
        " has no name to select by: use an index in [0, ", size, ")"));
  }
  std::vector<std::string> names;
  Message* found = nullptr;
  for (int i = 0; i < size; ++i) {
    Message* element = reflection.MutableRepeatedMessage(&parent, &field, i);
    const std::string element_name = element->GetReflection()->GetString(*element, name);
    if (element_name == selector) {
      if (found != nullptr) {
        return absl::InvalidArgumentError(absl::StrCat(
            where, ": two elements of ", field.name(), " are named '", selector,
            "': select by index instead"));
      }
      found = element;
    }
    names.push_back(absl::StrCat("'", element_name, "'"));
  }
  if (found == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": no element of ", field.name(), " is named '", selector, "'; names: ",
        names.empty() ? "none (the field is empty)" : absl::StrJoin(names, ", "),
        ", or an index in [0, ", size, ")"));
  }
  return found;
}

// Text format wants strings quoted; a shell-friendly bare word is quoted here.
std::string ValueText(const FieldDescriptor& field, const std::string& value) {
  const bool is_text = field.type() == FieldDescriptor::TYPE_STRING ||
                       field.type() == FieldDescriptor::TYPE_BYTES;
  if (!is_text || absl::StartsWith(value, "\"") || absl::StartsWith(value, "'")) return value;
  return absl::StrCat("\"", absl::CEscape(value), "\"");
}

absl::Status SetValue(Message& message, const FieldDescriptor& field, const std::string& value,
                      const std::string& where) {
  google::protobuf::TextFormat::Parser parser;
  ValueErrors errors;
  parser.RecordErrorsTo(&errors);
  if (field.is_repeated()) message.GetReflection()->ClearField(&message, &field);
  if (!parser.ParseFieldValueFromString(ValueText(field, value), &field, &message)) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": '", value, "' is not a valid ", field.type_name(),
        field.enum_type() != nullptr ? absl::StrCat(" of ", field.enum_type()->name()) : "",
        errors.text().empty() ? "" : absl::StrCat(" (", errors.text(), ")")));
  }
  return absl::OkStatus();
}

// analysis_parameters[key] = value: the map entry with that key, added when absent.
absl::Status SetMapValue(Message& parent, const FieldDescriptor& field, const std::string& key,
                         const std::string& value, const std::string& where) {
  const Descriptor& entry_type = *field.message_type();
  const FieldDescriptor& key_field = *entry_type.map_key();
  const FieldDescriptor& value_field = *entry_type.map_value();
  if (key_field.type() != FieldDescriptor::TYPE_STRING) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": only maps with string keys can be overridden"));
  }
  if (value_field.type() == FieldDescriptor::TYPE_MESSAGE) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": the map's values are messages; only scalar values can be set"));
  }
  const Reflection& reflection = *parent.GetReflection();
  Message* entry = nullptr;
  for (int i = 0; i < reflection.FieldSize(parent, &field) && entry == nullptr; ++i) {
    Message* candidate = reflection.MutableRepeatedMessage(&parent, &field, i);
    if (candidate->GetReflection()->GetString(*candidate, &key_field) == key) entry = candidate;
  }
  if (entry == nullptr) {
    entry = reflection.AddMessage(&parent, &field);
    entry->GetReflection()->SetString(entry, &key_field, key);
  }
  return SetValue(*entry, value_field, value, where);
}

absl::Status Apply(const std::string& assignment, Message& root) {
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    return absl::InvalidArgumentError(absl::StrCat("override '", assignment,
                                                   "' must be path=value, e.g. "
                                                   "contact.default_pair.restitution=0.5"));
  }
  const std::string path = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  ASSIGN_OR_RETURN(std::vector<Segment> segments, SplitPath(path));

  const std::string where = absl::StrCat("override ", path);
  Message* message = &root;
  std::string walked;
  for (size_t s = 0; s < segments.size(); ++s) {
    const Segment& segment = segments[s];
    const bool last = s + 1 == segments.size();
    const Descriptor& type = *message->GetDescriptor();
    const FieldDescriptor* field = type.FindFieldByName(segment.field);
    if (field == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": ", walked.empty() ? type.name() : walked, " has no field '", segment.field,
          "'; its fields: ", FieldNames(type)));
    }
    absl::StrAppend(&walked, walked.empty() ? "" : ".", segment.field);
    const Reflection& reflection = *message->GetReflection();
    if (field->is_map()) {
      if (!last || !segment.selector) {
        return absl::InvalidArgumentError(absl::StrCat(
            where, ": ", walked, " is a map: write ", walked, "[<key>]=<value>"));
      }
      return SetMapValue(*message, *field, *segment.selector, value, where);
    }
    const bool is_message = field->type() == FieldDescriptor::TYPE_MESSAGE;
    if (segment.selector && !(is_message && field->is_repeated())) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": ", walked, " is not a repeated message, so it takes no [", *segment.selector,
          "]"));
    }
    if (last) {
      if (is_message) {
        return absl::InvalidArgumentError(absl::StrCat(
            where, ": ", walked, " is a message (", field->message_type()->name(),
            "): name one of its fields: ", FieldNames(*field->message_type())));
      }
      return SetValue(*message, *field, value, where);
    }
    if (!is_message) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": ", walked, " is a ", field->type_name(), ", not a message: no field '",
          segments[s + 1].field, "' below it"));
    }
    if (field->is_repeated()) {
      if (!segment.selector) {
        return absl::InvalidArgumentError(absl::StrCat(
            where, ": ", walked, " is repeated: select one element, ", walked, "[<index>]",
            field->message_type()->FindFieldByName("name") != nullptr
                ? absl::StrCat(" or ", walked, "[<name>]")
                : ""));
      }
      ASSIGN_OR_RETURN(message, SelectElement(*message, *field, *segment.selector, where));
      absl::StrAppend(&walked, "[", *segment.selector, "]");
    } else {
      message = reflection.MutableMessage(message, field);
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ApplyOverride(const std::string& assignment, Message& message) {
  // Walking the path creates sub-messages as it goes; a copy keeps a failed override from
  // leaving any of them behind.
  std::unique_ptr<Message> copy(message.New());
  copy->CopyFrom(message);
  RETURN_IF_ERROR(Apply(assignment, *copy));
  message.CopyFrom(*copy);
  return absl::OkStatus();
}

absl::StatusOr<std::vector<std::string>> SplitOverrideList(absl::string_view list) {
  std::vector<std::string> assignments;
  if (list.empty()) return assignments;
  std::string current;
  auto close_assignment = [&](size_t position) -> absl::Status {
    if (current.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--set='", list, "': empty assignment before position ", position,
          "; allowed: path=value items separated by single commas (\\, for a comma in a value)"));
    }
    assignments.push_back(std::move(current));
    current.clear();
    return absl::OkStatus();
  };
  for (size_t i = 0; i < list.size(); ++i) {
    const char c = list[i];
    if (c == '\\') {
      if (i + 1 == list.size()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "--set='", list, "': a lone backslash ends it; allowed escapes: \\, and \\\\"));
      }
      const char next = list[i + 1];
      if (next == ',' || next == '\\') {
        current.push_back(next);
        ++i;
        continue;
      }
      // Any other backslash is the value's own (a text-format escape such as \n in a string).
      current.push_back(c);
    } else if (c == ',') {
      RETURN_IF_ERROR(close_assignment(i));
    } else {
      current.push_back(c);
    }
  }
  RETURN_IF_ERROR(close_assignment(list.size()));
  return assignments;
}

std::string JoinOverrideList(const std::vector<std::string>& assignments) {
  std::string list;
  for (const std::string& assignment : assignments) {
    if (!list.empty()) list.push_back(',');
    for (size_t i = 0; i < assignment.size(); ++i) {
      const char c = assignment[i];
      // A backslash is doubled only where Split would read it as an escape: before a comma or
      // a backslash, or at the end; elsewhere it stays single, as the user typed it.
      const bool escape_backslash =
          c == '\\' && (i + 1 == assignment.size() || assignment[i + 1] == ',' ||
                         assignment[i + 1] == '\\');
      if (c == ',' || escape_backslash) list.push_back('\\');
      list.push_back(c);
    }
  }
  return list;
}

absl::Status ApplyOverrides(const std::vector<std::string>& assignments, Message& message) {
  for (const std::string& assignment : assignments) {
    RETURN_IF_ERROR(ApplyOverride(assignment, message));
  }
  return absl::OkStatus();
}

}  // namespace granular
