"""Model A, ``rigid_3dof``: the rotor tilts about its centre of mass; the AB-plane point, the
axial position, the spin and the inner-ring angle are its degrees of freedom (one AB with its
end face). ``pack`` turns a Config into its arrays, ``rhs`` and ``events`` are its compiled
functions, ``binding`` binds them to the solver (importing it compiles nothing, but loads
numba)."""
