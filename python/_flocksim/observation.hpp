// The Python view of an Observation and of a Decision, shared by Python
// controllers (py_controller.cpp) and flocksim.ParallelEnv (parallel_env.cpp).
#pragma once

#include <string>
#include <vector>

#include "common.hpp"
#include "flocksim/controller.hpp"

namespace flocksim::python {

/// A message body sent from Python: bytes as given, or a pickled dict. Plain
/// bytes, so the medium copies and frees it without the GIL.
struct PyPayload {
  std::string data;
  bool pickled = false;  ///< data is pickle.dumps(a dict)
};

/// An Observation copied for Python (a controller may keep it after decide()).
struct PyObservation {
  Observation obs;               ///< inbox cleared: the messages are in `messages`
  std::vector<Message> messages;
  explicit PyObservation(const Observation& o);
};

/// A decision built in Python: the command fields and the outbox.
struct PyDecision {
  Command command;
  std::vector<Message> outbox;
};

/// Python object of a message payload: bytes, a dict, or None for a C++ method's message.
py::object payload_object(const Payload& p);
/// The payload of a Python value: bytes/bytearray kept, a dict pickled; TypeError otherwise.
Payload payload_of(py::handle value);
/// The observation as a dict of numpy arrays and Python values (ParallelEnv).
py::dict observation_dict(const Observation& o);

void bind_observation(py::module_& m);

}  // namespace flocksim::python
