rule fig06_blade_sweep:
    """phi_s and epsilon against n_s, one line per (a_s, b_s, V)."""
    input:
        "results/tables/spreading.parquet",
    output:
        "results/figures/fig06_blade_sweep.png",
    log:
        "results/logs/fig06_blade_sweep.log",
    conda:
        "../envs/powderbed.yaml"
    script:
        "../scripts/fig06_blade_sweep.py"
