// Constants every program shares (`Program::source` puts this file first in each).

const PI: f32 = 3.141592653589793;
