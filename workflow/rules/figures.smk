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


rule fig11_roller_vs_blade:
    """phi_s and epsilon against V, roller and optimised blade, realistic
    grains; error bars are the spread over the replicate seeds."""
    input:
        "results/tables/spreading.parquet",
    output:
        "results/figures/fig11_roller_vs_blade.png",
    log:
        "results/logs/fig11_roller_vs_blade.log",
    conda:
        "../envs/powderbed.yaml"
    script:
        "../scripts/fig11_roller_vs_blade.py"
