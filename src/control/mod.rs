//! Tasks, priorities and hierarchies: the balance task and the manipulability / position controllers (method.md section 6).
