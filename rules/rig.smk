# Figs. 7-8 of the paper: hydraulic mount D on the rig, with its fluid and approximate models: the
# waveforms (Fig. 7), the dynamic stiffness over frequency and amplitude (Fig. 8), the quasi-linear
# parameters read off it, and the fluid model's stiffness as the measured table of Fig. 4.


if STUDIES["fig7"]:

    rule fig7_waveforms:
        input:
            fluid=FLUID,
            approximate=APPROXIMATE,
        output:
            table=reported(
                "results/fig7_waveforms.csv",
                "report/fig7_data.rst",
                THE_PAPER,
                "3. Data of the figures",
                7,
                "Fig. 7 data",
                "rig waveforms",
            ),
            fluid=temp("results/fig7_waveforms_fluid.csv"),
            approximate=temp("results/fig7_waveforms_approximate.csv"),
        params:
            point=lambda wildcards: "--freq-hz {freq_hz} --amplitude-pp-mm {amplitude_pp_mm}".format(**config["fig7"]),
            solver=config["solvers"]["rig"],
        shell:
            "{params.hydromount} waveform --mount {input.fluid} --label fluid {params.point} --solver {params.solver}"
            " --out {output.fluid}"
            " --then waveform --mount {input.approximate} --label approximate {params.point}"
            " --solver {params.solver} --out {output.approximate}"
            " --then concat --out {output.table} {output.fluid} {output.approximate} 2> {log}"


if STUDIES["fig7"]:

    rule fig7_figure:
        input:
            waveforms=rules.fig7_waveforms.output.table,
        output:
            **figure(
                "figures/fig7_waveforms",
                "report/fig7.rst",
                THE_PAPER,
                7,
                "Fig. 7",
                "rig waveforms, 5 Hz, 1 mm p-p",
            ),
        shell:
            "{params.hydromount} plot-waveforms --waveforms {input.waveforms} --title "
            + shell_title(
                "Fig. 7: 5 Hz, X = 1 mm (p-p)",
                "Rig waveforms: {{fluid}} and {{approximate}}, {freq_hz:g} Hz, X = {amplitude_pp_mm:g} mm (p-p)".format(
                    **config["fig7"]
                ),
            )
            + " --out {output.pdf} --out {output.png} 2> {log}"


if STUDIES["fig8"]:

    rule fig8_sweep:
        # One job per model, all amplitudes: with the fast solver a sweep costs seconds, less than
        # starting a job per amplitude would.
        input:
            mount=lambda wildcards: RIG_MOUNTS[wildcards.model],
            # an approximate model reads the fluid model's file (its fluid_model)
            **({"fluid": FLUID} if FLUID else {}),
        output:
            table="results/fig8/{model}.csv",
        wildcard_constraints:
            model="|".join(RIG_MOUNTS),
        params:
            grid=frequency_grid(config["fig8"]),
            amplitudes=" ".join(f"--amplitude-pp-mm {a}" for a in FIG8_AMPLITUDES),
            solver=config["solvers"]["rig"],
        # long jobs first, so that the two cores stay busy to the end (issue 6: make all < 60 s)
        priority: 1
        shell:
            "{params.hydromount} stiffness --mount {input.mount} --label {wildcards.model} --solver {params.solver}"
            " {params.amplitudes} {params.grid} --out {output.table} 2> {log}"


if STUDIES["fig8"]:

    rule fig8_dynamic_stiffness:
        input:
            models=expand(rules.fig8_sweep.output.table, model=list(RIG_MOUNTS)),
        output:
            table=reported(
                "results/fig8_dynamic_stiffness.csv",
                "report/fig8_data.rst",
                THE_PAPER,
                "3. Data of the figures",
                8,
                "Fig. 8 data",
                "dynamic stiffness K*(f, X)",
            ),
        shell:
            "{params.hydromount} concat --out {output.table} {input.models} 2> {log}"


if STUDIES["fig8"]:

    rule fig8_figures:
        input:
            stiffness=rules.fig8_dynamic_stiffness.output.table,
        output:
            **figure(
                "figures/fig8_dynamic_stiffness",
                "report/fig8.rst",
                THE_PAPER,
                8,
                "Fig. 8",
                "dynamic stiffness of mount D", key="stiffness_",
            ),
            # the difference of the two models needs both
            **(
                figure(
                    "figures/fig8_model_difference",
                    "report/fig8_difference.rst",
                    BEYOND_THE_PAPER,
                    1,
                    "Fig. 8 difference",
                    "approximate minus fluid model", key="difference_",
                )
                if STUDIES["fig8_difference"]
                else {}
            ),
        shell:
            # one process for both (--then): Python, pandas and matplotlib start once
            "{params.hydromount} plot-stiffness --stiffness {input.stiffness} --title "
            + shell_title("Fig. 8: dynamic stiffness of mount D", "Rig dynamic stiffness: " + ", ".join(f"{{{m}}}" for m in RIG_MOUNTS))
            + " --out {output.stiffness_pdf} --out {output.stiffness_png}"
            + (
                " --then plot-stiffness --stiffness {input.stiffness}"
                " --difference approximate fluid --title 'Fig. 8, difference: approximate minus fluid model'"
                " --out {output.difference_pdf} --out {output.difference_png}"
                if STUDIES["fig8_difference"]
                else ""
            )
            + " 2> {log}"


if STUDIES["fig8"]:

    rule quasi_linear_estimates:
        input:
            stiffness=rules.fig8_dynamic_stiffness.output.table,
        output:
            table=reported(
                "results/quasi_linear_estimates.csv",
                "report/estimates.rst",
                BEYOND_THE_PAPER,
                "2. Tables",
                2,
                "quasi-linear estimates",
                "k_r, b_r, k_1, b_ie, m_ie per amplitude",
            ),
        shell:
            "{params.hydromount} estimate --stiffness {input.stiffness} --out {output.table} 2> {log}"


if STUDIES["measured_stiffness"]:

    rule mount_D_dynamic_stiffness:
        input:
            fluid=expand(rules.fig8_sweep.output.table, model="fluid"),
        output:
            table=reported(
                "results/mount_D_dynamic_stiffness.csv",
                "report/mount_D_stiffness.rst",
                THE_PAPER,
                "3. Data of the figures",
                5,
                "Fig. 4 mount D",
                "measured K* read by direct inversion",
            ),
        params:
            amplitude=DIRECT_INVERSION_AMPLITUDE,
        shell:
            # The fluid model's virtual measurement is the direct-inversion table of Fig. 4.
            "{params.hydromount} concat --where amplitude_pp_mm={params.amplitude} --out {output.table} {input.fluid} 2> {log}"
