"""What several experiments share, each named once.

The whiteboard and its wiping task (used by the whiteboard, wrong-pattern and capture experiments):

- :mod:`.board_geometry`: the board, the area of words, the two wiping modes, the eraser's yaw;
- :mod:`.wipe_request`: the request that generalises a wiping skill to a new area of words;
- :mod:`.board_run`: a path pressed onto the board, IK, MuJoCo, and the wiped fraction (coverage);
- :mod:`.wipe_new_area`: all of that for one skill, with its report files;
- :mod:`.board_figure`: the board figure.

The reports and the rest (used by every experiment):

- :mod:`.report_folder`: the report folder (staged, then moved into place) and its page;
- :mod:`.parameter_tables`: the paper's tables of patterns and (alpha_z, nfs);
- :mod:`.several`: one skill from all the demonstrations of a task, its table and figure;
- :mod:`.skill_figures`: demonstration / reproduction / generalisation and the search's progress;
- :mod:`.demonstrations`: the experiments' demonstration sets;
- :mod:`.progress`: weighted stages reported as one overall fraction;
- :mod:`.mujoco_verdict`: MuJoCo's verdict on a run in words (PASS, FAIL and why, not simulated).
"""
