"""The subcommands of ``tcontact``: their names in ``tcontact --help`` order and their one-line help.

Nothing imported here, so that the program can list every subcommand and load only the
module of the one it runs (each imports what its command needs: ``tcontact hertz`` no solver
kernels, ``tcontact view`` no solver at all); each module's ``add_parser`` takes its help from here.
"""

SUBCOMMANDS = {
    "hertz": "Hertz contact ellipse (exact; --table adds the paper's tabulated variant)",
    "solve": "solve a normal contact problem (grid solver by default)",
    "demo": "run the main study (Tab. 1 and S1002/UIC60) and write its report",
    "view": "open a rerun recording (.rrd) in the viewer",
    "sweep": "run a parameter study (shifts, loads, profiles, methods) into a study folder",
    "geometry": "wheel/rail contact points over lateral shifts",
    "profiles": "a wheel/rail profile pair: contact points, Δr, conicity, curvature, smoothing",
    "compare": "the paper's Tab. 1 (and with --sweep its S1002/UIC60 shift sweep): all methods vs grid",
    "wheelset": "both wheels of a wheelset at lateral displacement, yaw and roll (Manchester benchmark conventions)",
}
