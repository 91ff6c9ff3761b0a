"""Benchmarks that print their figures side by side with a baseline, in one run.

    python -m hexlib.bench sim     # simulator: raw mujoco.rollout vs hexlib trials
    python -m hexlib.bench bo      # optimisers: hexlib.bo vs BoTorch, scikit-optimize, random search
    python -m hexlib.bench bo --suite quick|ablation|batch|hexapod
    python -m hexlib.bench kernels # the float tests under other BLAS kernels and numpy dispatch levels
"""
