$schema: "https://json-schema.org/draft/2020-12/schema"
description: hydromount pipeline configuration
type: object
properties:
  vehicle: {type: string, description: vehicle parameter file}
  mounts:
    type: object
    properties:
      rubber: {type: string}
      quasi_linear: {type: string}
      direct_inversion: {type: string}
    required: [rubber, quasi_linear, direct_inversion]
    additionalProperties: false
  paper_results: {type: string, description: the paper's printed results}
  replication_notes: {type: string, description: our explanations of differences}
  fig4:
    type: object
    properties:
      freq_min_hz: {type: number, exclusiveMinimum: 0}
      freq_max_hz: {type: number, exclusiveMinimum: 0}
      freq_step_hz: {type: number, exclusiveMinimum: 0}
    required: [freq_min_hz, freq_max_hz, freq_step_hz]
    additionalProperties: false
  fig9:
    type: object
    properties:
      force_amplitude_n: {type: number, exclusiveMinimum: 0}
      force_freq_hz: {type: number, exclusiveMinimum: 0}
      duration_s: {type: number, exclusiveMinimum: 0}
      sample_rate_hz: {type: number, exclusiveMinimum: 0}
      window: {enum: [end_taper, rectangular, hann]}
    required: [force_amplitude_n, force_freq_hz, duration_s, sample_rate_hz, window]
    additionalProperties: false
required: [vehicle, mounts, paper_results, replication_notes, fig4, fig9]
additionalProperties: false
