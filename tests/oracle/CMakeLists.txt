# The SLICOT oracle of the SSM (docs/ssm.md): the driver that writes the scaled, mean-removed
# parts the Octave script identifies from. Regenerating the oracle numbers needs Octave
# (tests/oracle/regenerate.sh); the suite only reads tests/data/ssm-oracle/*.json.
add_executable(ssm_oracle_data SsmOracleData.cpp)
target_link_libraries(ssm_oracle_data PRIVATE koopman_data kw_warnings)
