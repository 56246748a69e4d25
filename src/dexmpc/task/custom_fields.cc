#include "dexmpc/task/custom_fields.h"

#include <algorithm>

#include "dexmpc/core/error.h"

namespace dexmpc {

std::vector<TextField> TextFields(const mjModel* m) {
  std::vector<TextField> fields;
  for (int i = 0; i < m->ntext; ++i) {
    const char* name = m->names + m->name_textadr[i];
    const char* data = m->text_data + m->text_adr[i];
    fields.push_back({name, std::string(data, std::max(0, m->text_size[i] - 1))});
  }
  return fields;
}

std::optional<std::string> FindText(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_TEXT, name.c_str());
  if (id < 0) return std::nullopt;
  return std::string(m->text_data + m->text_adr[id], std::max(0, m->text_size[id] - 1));
}

std::optional<double> FindNumeric(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name.c_str());
  if (id < 0 || m->numeric_size[id] < 1) return std::nullopt;
  return m->numeric_data[m->numeric_adr[id]];
}

void CheckNumericFields(const mjModel* m, const std::string& prefix,
                        const std::vector<std::string>& known, const std::string& file) {
  for (int i = 0; i < m->nnumeric; ++i) {
    const std::string name = m->names + m->name_numericadr[i];
    if (name.rfind(prefix, 0) != 0) continue;
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw InputError(file, "<numeric name=\"" + name + "\">", "unknown setting (known: " + list + ")");
  }
}

}  // namespace dexmpc
