"""Model B, ``rigid_5dof``: the free 5-DOF rigid rotor on an upper and a lower AB, each with its
own inner ring. ``layout`` holds its tables, ``pack`` turns a Config into its arrays, ``rhs`` and
``events`` are its compiled functions, ``binding`` binds them to the solver."""
