#include "observation.hpp"

#include <fmt/format.h>

namespace flocksim::python {

PyObservation::PyObservation(const Observation& o) : obs(o), messages(o.inbox.begin(), o.inbox.end()) {
  obs.inbox = {};
}

py::object payload_object(const Payload& p) {
  const PyPayload* body = p.get_if<PyPayload>();
  if (!body) return py::none();
  py::bytes bytes(body->data);
  if (body->pickled) return py::module_::import("pickle").attr("loads")(bytes);
  return bytes;
}

Payload payload_of(py::handle value) {
  PyPayload body;
  if (py::isinstance<py::bytes>(value)) {
    body.data = value.cast<std::string>();
  } else if (PyByteArray_Check(value.ptr())) {
    body.data.assign(PyByteArray_AsString(value.ptr()), static_cast<std::size_t>(PyByteArray_Size(value.ptr())));
  } else if (py::isinstance<py::dict>(value)) {
    body.data = py::module_::import("pickle").attr("dumps")(value).cast<std::string>();
    body.pickled = true;
  } else {
    throw py::type_error(fmt::format("a message payload must be bytes or a dict, not {}",
                                     py::str(value.get_type().attr("__name__")).cast<std::string>()));
  }
  return Payload(std::move(body));
}

namespace {

py::array neighbour_points(const Observation& o, bool velocity) {
  std::vector<Vec3> p;
  p.reserve(o.neighbours.size());
  for (const NeighbourReading& r : o.neighbours) p.push_back(velocity ? r.velocity : r.relative_position);
  return points_copy(p);
}

py::array neighbour_ids(const Observation& o) {
  py::array_t<int> a(static_cast<py::ssize_t>(o.neighbours.size()));
  for (std::size_t i = 0; i < o.neighbours.size(); ++i) a.mutable_at(static_cast<py::ssize_t>(i)) = o.neighbours[i].id;
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array neighbour_distances(const Observation& o) {
  py::array_t<double> a(static_cast<py::ssize_t>(o.neighbours.size()));
  for (std::size_t i = 0; i < o.neighbours.size(); ++i)
    a.mutable_at(static_cast<py::ssize_t>(i)) = o.neighbours[i].distance;
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::object optional_vec(const std::optional<Vec3>& v) { return v ? py::object(vec_copy(*v)) : py::object(py::none()); }

py::list inbox_list(const std::vector<Message>& messages) {
  py::list l;
  for (const Message& msg : messages) l.append(py::make_tuple(msg.sender, payload_object(msg.payload)));
  return l;
}

}  // namespace

py::dict observation_dict(const Observation& o) {
  py::dict d;
  d["self"] = o.self;
  d["step"] = o.step;
  d["time"] = o.time;
  d["dt"] = o.dt;
  d["position"] = optional_vec(o.position);
  d["heading"] = o.heading ? py::object(py::float_(*o.heading)) : py::object(py::none());
  d["speed"] = o.speed;
  d["velocity"] = optional_vec(o.velocity);
  d["neighbour_ids"] = neighbour_ids(o);
  d["neighbour_positions"] = neighbour_points(o, false);
  d["neighbour_distances"] = neighbour_distances(o);
  d["neighbour_velocities"] = neighbour_points(o, true);
  d["obstacle_echoes"] = points_copy(o.obstacle_echoes);
  d["obstacle_normals"] = points_copy(o.obstacle_normals);
  return d;
}

void bind_observation(py::module_& m) {
  py::class_<PyObservation>(m, "Observation", R"doc(
What one robot senses at one step: nothing else (the observation-only
contract). Read-only; arrays are float64 copies (K neighbours, M echoes).)doc")
      .def_property_readonly("self", [](const PyObservation& p) { return p.obs.self; }, "own robot id")
      .def_property_readonly("step", [](const PyObservation& p) { return p.obs.step; }, "step index k")
      .def_property_readonly("time", [](const PyObservation& p) { return p.obs.time; }, "k·dt, s")
      .def_property_readonly("dt", [](const PyObservation& p) { return p.obs.dt; }, "control period, s")
      .def_property_readonly("position", [](const PyObservation& p) { return optional_vec(p.obs.position); },
                             "own position (3,), m, or None if the robot cannot localise itself")
      .def_property_readonly("heading", [](const PyObservation& p) -> py::object {
        return p.obs.heading ? py::object(py::float_(*p.obs.heading)) : py::object(py::none());
      }, "own heading θ, rad (unicycle robots; None otherwise)")
      .def_property_readonly("speed", [](const PyObservation& p) { return p.obs.speed; }, "own forward speed (odometry, last step), m/s")
      .def_property_readonly("velocity", [](const PyObservation& p) { return optional_vec(p.obs.velocity); },
                             "own velocity (3,), m/s (double-integrator and constant-speed robots; None otherwise)")
      .def_property_readonly("neighbour_ids", [](const PyObservation& p) { return neighbour_ids(p.obs); },
                             "(K,) int ids of the robots sensed, ascending")
      .def_property_readonly("neighbour_positions", [](const PyObservation& p) { return neighbour_points(p.obs, false); },
                             "(K, 3) relative positions neighbour − self, m (world axes)")
      .def_property_readonly("neighbour_distances", [](const PyObservation& p) { return neighbour_distances(p.obs); },
                             "(K,) distances, m")
      .def_property_readonly("neighbour_velocities", [](const PyObservation& p) { return neighbour_points(p.obs, true); },
                             "(K, 3) neighbour velocities, m/s (a tracking sensor's reading)")
      .def_property_readonly("obstacle_echoes", [](const PyObservation& p) { return points_copy(p.obs.obstacle_echoes); },
                             "(M, 3) sonar returns relative to self, m")
      .def_property_readonly("obstacle_normals", [](const PyObservation& p) { return points_copy(p.obs.obstacle_normals); },
                             "(M, 3) outward surface normals at the echoes")
      .def_property_readonly("inbox", [](const PyObservation& p) { return inbox_list(p.messages); },
                             "messages delivered this step: [(sender, payload)], payload bytes, a dict, or None (a C++ method's message)")
      .def("to_dict", [](const PyObservation& p) {
        py::dict d = observation_dict(p.obs);
        d["inbox"] = inbox_list(p.messages);
        return d;
      }, "The fields as a dict.")
      .def("__repr__", [](const PyObservation& p) {
        return fmt::format("<flocksim.Observation robot={} step={} neighbours={} echoes={}>", p.obs.self, p.obs.step,
                           p.obs.neighbours.size(), p.obs.obstacle_echoes.size());
      });

  py::class_<PyDecision>(m, "Decision", R"doc(
Decision(velocity=None, acceleration=None, direction=None, forward_speed=0.0, turn_rate=0.0)

What a controller returns each step: the command field of its robots'
kinematics (holonomic: velocity, m/s; unicycle: forward_speed, m/s, and
turn_rate, rad/s; double_integrator: acceleration, m/s²; constant_speed:
direction) and the messages of send(). Vectors take 2 (z = 0) or 3 numbers.)doc")
      .def(py::init([](py::object velocity, py::object acceleration, py::object direction, double forward_speed,
                       double turn_rate) {
             PyDecision d;
             if (!velocity.is_none()) d.command.velocity = to_vec3(velocity, "velocity");
             if (!acceleration.is_none()) d.command.acceleration = to_vec3(acceleration, "acceleration");
             if (!direction.is_none()) d.command.direction = to_vec3(direction, "direction");
             d.command.forward_speed = forward_speed;
             d.command.turn_rate = turn_rate;
             return d;
           }),
           py::arg("velocity") = py::none(), py::arg("acceleration") = py::none(), py::arg("direction") = py::none(),
           py::arg("forward_speed") = 0.0, py::arg("turn_rate") = 0.0)
      .def_property("velocity", [](const PyDecision& d) { return vec_copy(d.command.velocity); },
                    [](PyDecision& d, py::object v) { d.command.velocity = to_vec3(v, "velocity"); }, "m/s (holonomic robots)")
      .def_property("acceleration", [](const PyDecision& d) { return vec_copy(d.command.acceleration); },
                    [](PyDecision& d, py::object v) { d.command.acceleration = to_vec3(v, "acceleration"); },
                    "m/s² (double-integrator robots)")
      .def_property("direction", [](const PyDecision& d) { return vec_copy(d.command.direction); },
                    [](PyDecision& d, py::object v) { d.command.direction = to_vec3(v, "direction"); },
                    "direction of motion (constant-speed robots; zero keeps the current one)")
      .def_property("forward_speed", [](const PyDecision& d) { return d.command.forward_speed; },
                    [](PyDecision& d, double v) { d.command.forward_speed = v; }, "m/s (unicycle robots)")
      .def_property("turn_rate", [](const PyDecision& d) { return d.command.turn_rate; },
                    [](PyDecision& d, double v) { d.command.turn_rate = v; }, "rad/s (unicycle robots)")
      .def("send", [](PyDecision& d, py::object payload, int to) {
        Message msg;
        msg.receiver = to;
        msg.payload = payload_of(payload);
        d.outbox.push_back(std::move(msg));
      }, py::arg("payload"), py::arg("to") = kBroadcast,
         "Queues a message: payload bytes or a dict (pickled), to a robot id or -1 (every robot in radio range).")
      .def_property_readonly("outbox", [](const PyDecision& d) {
        py::list l;
        for (const Message& msg : d.outbox) l.append(py::make_tuple(msg.receiver, payload_object(msg.payload)));
        return l;
      }, "the queued messages: [(receiver, payload)]");
}

}  // namespace flocksim::python
