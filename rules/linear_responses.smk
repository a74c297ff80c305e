# Figs. 4 and 9 of the paper: the linear vehicle's responses with the rubber and the quasi-linear mount,
# and mount D by direct inversion of its measured stiffness: accelerance (Fig. 4) and displacement
# spectra under an engine force (Fig. 9).


# The models of Figs. 4 and 9 that the study's mounts give.
FIG4_MODELS = [model for model in ("rubber", "quasi_linear", "direct_inversion") if STUDIES[f"fig4_{model}"]]
FIG9_MODELS = [model for model in ("rubber", "quasi_linear") if model in MOUNTS]


if STUDIES["fig4"]:

    rule fig4_accelerance:
        input:
            vehicle=VEHICLE,
            **{model: MOUNTS[model] for model in FIG4_MODELS},
            # the direct-inversion table: the pipeline's (rule mount_D_dynamic_stiffness) or the study's own
            **(
                {"table": rules.mount_D_dynamic_stiffness.output.table}
                if STUDIES["measured_stiffness"]
                else {"table": str(direct_inversion_table(DIRECT_INVERSION))} if "direct_inversion" in FIG4_MODELS else {}
            ),
        output:
            table=reported(
                "results/fig4_accelerance.csv",
                "report/fig4_data.rst",
                THE_PAPER,
                "3. Data of the figures",
                4,
                "Fig. 4 data",
                "accelerance FRFs",
            ),
        params:
            grid=frequency_grid(config["fig4"]),
        shell:
            "{params.hydromount} frf --vehicle {input.vehicle} "
            + " ".join(f"--mount {model}={{input.{model}}}" for model in FIG4_MODELS)
            + " --pair engine:engine --pair front_body:front_wheel --quantity accelerance {params.grid}"
            " --out {output.table} 2> {log}"


if STUDIES["fig4"]:

    rule fig4_figure:
        input:
            frf=rules.fig4_accelerance.output.table,
        output:
            **figure(
                "figures/fig4_accelerance",
                "report/fig4.rst",
                THE_PAPER,
                4,
                "Fig. 4",
                "accelerance, rubber vs mount D",
            ),
        params:
            title=title(
                "Fig. 4: accelerance spectra, rubber vs hydraulic mount D",
                "Accelerance: {vehicle}, " + " vs ".join(f"{{{model}}}" for model in FIG4_MODELS),
            ),
        shell:
            "{params.hydromount} plot-frf --frf {input.frf} --title '{params.title}' --out {output.pdf} --out {output.png} 2> {log}"


if STUDIES["fig9"]:

    rule fig9_displacement_spectra:
        input:
            vehicle=VEHICLE,
            **{model: MOUNTS[model] for model in FIG9_MODELS},
        output:
            table=reported(
                "results/fig9_displacement_spectra.csv",
                "report/fig9_data.rst",
                THE_PAPER,
                "3. Data of the figures",
                9,
                "Fig. 9 data",
                "displacement spectra",
            ),
        params:
            settings=FORCE_RECORD,
        shell:
            "{params.hydromount} spectra --vehicle {input.vehicle} "
            + " ".join(f"--mount {model}={{input.{model}}}" for model in FIG9_MODELS)
            + " --force-dof engine {params.settings} --out {output.table} 2> {log}"


if STUDIES["fig9"]:

    rule fig9_figure:
        input:
            spectra=rules.fig9_displacement_spectra.output.table,
        output:
            **figure(
                "figures/fig9_displacement_spectra",
                "report/fig9.rst",
                THE_PAPER,
                9,
                "Fig. 9",
                "displacement spectra, rubber vs mount D",
            ),
        params:
            title=title(
                "Fig. 9: displacement spectra, 1000 N engine force at 10 Hz",
                "Displacement spectra: {vehicle}, {force_amplitude_n:g} N engine force at {force_freq_hz:g} Hz",
            ),
        shell:
            "{params.hydromount} plot-spectra --spectra {input.spectra} --dof engine --dof front_body --dof front_wheel"
            " --dof center_body --dof rear_body --dof rear_wheel --title '{params.title}'"
            " --out {output.pdf} --out {output.png} 2> {log}"
