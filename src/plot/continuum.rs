//! Figures of the continuum model: m_a/m vs h, the 1/D scaling, work–precision.
