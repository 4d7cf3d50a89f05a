// choreo's typed errors (core/error.h) as Python exceptions, with the library's messages (the
// ones the CLI prints). choreo.Error is the base of all of them; each kind also derives from the
// builtin a Python caller expects: ValueError for bad arguments and bad data, OSError (its
// FileNotFoundError for a missing file) when the operating system refuses a file.
#include <exception>

#include "core/error.h"
#include "python/bindings.h"

namespace choreo::python {
namespace {

struct ErrorClass {
  ErrorKind kind;
  const char* name;
  PyObject* builtin;
  const char* doc;
};

// A new exception class `choreo.<name>(choreo.Error, builtin)`.
py::object MakeClass(py::module_& m, const char* name, py::handle bases, const char* doc) {
  py::dict namespace_;
  namespace_["__doc__"] = doc;
  namespace_["__module__"] = "choreo";
  py::object cls = py::module_::import("builtins").attr("type")(name, bases, namespace_);
  m.attr(name) = cls;
  return cls;
}

}  // namespace

void BindErrors(py::module_& m) {
  // Leaked on purpose: the translator may run during interpreter shutdown.
  static py::object* base = new py::object(MakeClass(
      m, "Error", py::make_tuple(py::handle(PyExc_Exception)),
      "Base class of every error choreo raises; the message names the file or the argument."));
  static const ErrorClass classes[] = {
      {ErrorKind::kUsage, "UsageError", PyExc_ValueError,
       "A bad argument or setting value (the CLI's usage error, exit code 2)."},
      {ErrorKind::kNotFound, "NotFoundError", PyExc_FileNotFoundError,
       "A file or folder that does not exist."},
      {ErrorKind::kIo, "FileError", PyExc_OSError,
       "The operating system refused a read or a write."},
      {ErrorKind::kFormat, "FormatError", PyExc_ValueError,
       "A file whose content is malformed or unsupported."},
      {ErrorKind::kInvalidInput, "InvalidInputError", PyExc_ValueError,
       "Well-formed input the algorithm cannot use (NaN, too short, ...)."},
      {ErrorKind::kSchemaMismatch, "SchemaError", PyExc_ValueError,
       "A database or file of another schema version, or a bad checksum."},
      {ErrorKind::kInternal, "InternalError", PyExc_RuntimeError, "A bug in choreo."},
  };
  static std::vector<py::object*> objects;
  for (const ErrorClass& c : classes) {
    objects.push_back(
        new py::object(MakeClass(m, c.name, py::make_tuple(*base, py::handle(c.builtin)), c.doc)));
  }
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      for (std::size_t i = 0; i < objects.size(); ++i) {
        if (classes[i].kind == e.kind()) {
          PyErr_SetString(objects[i]->ptr(), e.what());
          return;
        }
      }
      PyErr_SetString(base->ptr(), e.what());
    }
  });
}

}  // namespace choreo::python
