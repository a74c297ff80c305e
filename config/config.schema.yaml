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
    required: [rubber, quasi_linear]
    additionalProperties: false
  paper_results: {type: string, description: the paper's printed results}
required: [vehicle, mounts, paper_results]
additionalProperties: false
