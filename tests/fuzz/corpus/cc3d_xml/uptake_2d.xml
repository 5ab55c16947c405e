<!-- examples/models/chemotaxis_2d.toml written in CompuCell3D's XML (cellpotts' own file, in
     CompuCell3D's format: Chemotaxis plugin, DiffusionSolverFE with SecretionData); the two must
     read as the same model (tests/model/test_model_file.cpp). -->
<CompuCell3D>
    <Potts>
        <Dimensions x="120" y="60" z="1"/>
        <Steps>3000</Steps>
        <Temperature>10</Temperature>
        <NeighborOrder>2</NeighborOrder>
        <RandomSeed>1</RandomSeed>
    </Potts>

    <Plugin Name="CellType">
        <CellType TypeName="Medium" TypeId="0"/>
        <CellType TypeName="Source" TypeId="1" Freeze=""/>
        <CellType TypeName="Mobile" TypeId="2"/>
    </Plugin>

    <Plugin Name="Volume">
        <VolumeEnergyParameters CellType="Mobile" LambdaVolume="2" TargetVolume="25"/>
    </Plugin>

    <Plugin Name="Contact">
        <Energy Type1="Medium" Type2="Mobile">10</Energy>
        <Energy Type1="Mobile" Type2="Mobile">14</Energy>
        <Energy Type1="Source" Type2="Mobile">14</Energy>
        <NeighborOrder>2</NeighborOrder>
    </Plugin>

    <Plugin Name="ConnectivityGlobal">
        <Penalty Type="Mobile">1000000</Penalty>
    </Plugin>

    <Plugin Name="Chemotaxis">
        <ChemicalField Name="attractant">
            <ChemotaxisByType Type="Mobile" Lambda="50" ChemotactTowards="Medium"/>
        </ChemicalField>
    </Plugin>

    <Steppable Type="DiffusionSolverFE">
        <DiffusionField Name="attractant">
            <DiffusionData>
                <FieldName>attractant</FieldName>
                <DiffusionConstant>1.0</DiffusionConstant>
                <DecayConstant>0.0005</DecayConstant>
            </DiffusionData>
            <SecretionData>
                <Secretion Type="Source">1.0</Secretion>
                <Uptake Type="Mobile" MaxUptake="0.05" RelativeUptakeRate="0.2"/>
            </SecretionData>
        </DiffusionField>
    </Steppable>

    <Steppable Type="UniformInitializer">
        <Region>
            <BoxMin x="2" y="5" z="0"/>
            <BoxMax x="6" y="55" z="1"/>
            <Gap>0</Gap>
            <Width>4</Width>
            <Types>Source</Types>
        </Region>
        <Region>
            <BoxMin x="80" y="15" z="0"/>
            <BoxMax x="110" y="45" z="1"/>
            <Gap>0</Gap>
            <Width>5</Width>
            <Types>Mobile</Types>
        </Region>
    </Steppable>
</CompuCell3D>
