<PAMDataset>
  <PAMRasterBand band="1">
    <Metadata>
      <MDI key="STATISTICS_MAXIMUM">8642</MDI>
      <MDI key="STATISTICS_MEAN">2378.955575059</MDI>
      <MDI key="STATISTICS_MINIMUM">192</MDI>
      <MDI key="STATISTICS_STDDEV">1492.2448027782</MDI>
      <MDI key="STATISTICS_VALID_PERCENT">90.92</MDI>
    </Metadata>
  </PAMRasterBand>
</PAMDataset>
