"""Generated exercises: one family per kind of exercise of the course, each drawn from a seed, solved by
the library and verified a second, independent way before anyone sees it (PrairieLearn's
``server.py`` pattern: draw the parameters, then compute the answers).

The pipeline is the same for every family, and for the June 2024 exam fed in as data:

    params = family.draw(rng)            # statement data, SI units; redrawn while family.reject(params)
    solution = family.solve(params)      # the library's answer, symbolic and numeric
    checks = family.verify(params, solution)   # independent: Pinocchio, simulation, finite differences
    variant = family.variant(seed, params, solution, checks)   # statement, solution text, answers

``variant.generate(name, seed)`` runs it; ``families.family(name)`` finds a family by its key
(``ex1`` dynamics by moving frames, ``ex2`` redundancy resolution, ``ex3`` elastic-joint regulation,
``ex4`` fault detection). This package sits on top of every other layer of ``helpers``.
"""
