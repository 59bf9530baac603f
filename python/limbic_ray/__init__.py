"""A Ray front for limbic's experiments.

``python -m limbic_ray figure ...`` asks the harness which runs a figure needs
(``limbic experiment --plan --json``), runs each as a Ray task on any node of the cluster
(``limbic run`` with the same configuration), writes every run's files into the experiment's
folder, and lets ``limbic experiment`` draw the figure from them (it reuses finished runs).
``python -m limbic_ray tune ...`` sweeps task-file parameters with Ray Tune.
"""

__version__ = "0.1.0"
