<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="pt_BR">
<context>
    <name>QObject</name>
    <message>
        <source>Cannot open recording</source>
        <translation>Não foi possível abrir a gravação</translation>
    </message>
</context>
<context>
    <name>rwp::app::ScriptedRun</name>
    <message>
        <source>Cannot connect</source>
        <translation>Não foi possível conectar</translation>
    </message>
    <message>
        <source>Cannot connect to %1</source>
        <translation>Não foi possível conectar a %1</translation>
    </message>
</context>
<context>
    <name>rwp::lab::Experiment</name>
    <message>
        <source>periodic %1 rad, %2 s every %3 s from %4 s%5</source>
        <translation>periódica %1 rad, %2 s a cada %3 s a partir de %4 s%5</translation>
    </message>
    <message>
        <source>, unbounded</source>
        <translation>, sem fim</translation>
    </message>
    <message>
        <source>, %1 pulses</source>
        <translation>, %1 pulsos</translation>
    </message>
    <message>
        <source>none</source>
        <translation>nenhuma</translation>
    </message>
    <message>
        <source>1 pulse, ends at %1 s</source>
        <translation>1 pulso, termina em %1 s</translation>
    </message>
    <message>
        <source>%1 pulses, ends at %2 s</source>
        <translation>%1 pulsos, termina em %2 s</translation>
    </message>
    <message>
        <source>set %1</source>
        <translation>definir %1</translation>
    </message>
    <message>
        <source>mode %1</source>
        <translation>modo %1</translation>
    </message>
    <message>
        <source>reference: %1</source>
        <translation>referência: %1</translation>
    </message>
    <message>
        <source>arm</source>
        <translation>armar</translation>
    </message>
    <message>
        <source>disarm</source>
        <translation>desarmar</translation>
    </message>
    <message>
        <source>clear faults</source>
        <translation>limpar falhas</translation>
    </message>
    <message>
        <source>wait %1 s</source>
        <translation>esperar %1 s</translation>
    </message>
    <message>
        <source>wait until the reference ends, then %1 s</source>
        <translation>esperar o fim da referência e mais %1 s</translation>
    </message>
    <message>
        <source>wait until the reference ends</source>
        <translation>esperar o fim da referência</translation>
    </message>
    <message>
        <source>record %1</source>
        <translation>gravar %1</translation>
    </message>
    <message>
        <source>stop recording</source>
        <translation>parar a gravação</translation>
    </message>
    <message>
        <source>en</source>
        <extracomment>The code of this translation&apos;s language (as in rwpbench_&lt;code&gt;.ts, e.g. pt_BR): a lab file&apos;s title_&lt;code&gt;, description_&lt;code&gt; and label_&lt;code&gt; are shown in this language.</extracomment>
        <translation>pt_BR</translation>
    </message>
</context>
<context>
    <name>rwp::links::Texts</name>
    <message>
        <source>ok</source>
        <translation>ok</translation>
    </message>
    <message>
        <source>refused: the link has not been healthy for 500 ms yet</source>
        <translation>recusado: o enlace ainda não está saudável há 500 ms</translation>
    </message>
    <message>
        <source>refused: a fault is latched (clear it first)</source>
        <translation>recusado: há uma falha travada (limpe-a primeiro)</translation>
    </message>
    <message>
        <source>refused: the fault condition is still present</source>
        <translation>recusado: a condição de falha ainda está presente</translation>
    </message>
    <message>
        <source>refused: not allowed in the current state</source>
        <translation>recusado: não permitido no estado atual</translation>
    </message>
    <message>
        <source>refused: invalid argument</source>
        <translation>recusado: argumento inválido</translation>
    </message>
    <message>
        <source>refused: busy, a previous change is still pending</source>
        <translation>recusado: ocupado, uma alteração anterior ainda está pendente</translation>
    </message>
    <message>
        <source>refused: not supported by this firmware</source>
        <translation>recusado: não suportado por este firmware</translation>
    </message>
    <message>
        <source>refused</source>
        <translation>recusado</translation>
    </message>
    <message>
        <source>this board cannot store parameters: defaults</source>
        <translation>esta placa não guarda parâmetros: valores padrão</translation>
    </message>
    <message>
        <source>parameters loaded from the board&apos;s memory</source>
        <translation>parâmetros carregados da memória da placa</translation>
    </message>
    <message>
        <source>no saved parameters: defaults</source>
        <translation>nenhum parâmetro salvo: valores padrão</translation>
    </message>
    <message>
        <source>saved parameters damaged (CRC): defaults</source>
        <translation>parâmetros salvos corrompidos (CRC): valores padrão</translation>
    </message>
    <message>
        <source>saved parameters are from another firmware version: defaults</source>
        <translation>os parâmetros salvos são de outra versão do firmware: valores padrão</translation>
    </message>
    <message>
        <source>a saved parameter is out of range: defaults</source>
        <translation>um parâmetro salvo está fora da faixa: valores padrão</translation>
    </message>
    <message>
        <source>the board&apos;s memory could not be read: defaults</source>
        <translation>não foi possível ler a memória da placa: valores padrão</translation>
    </message>
    <message>
        <source>unknown boot flag: defaults</source>
        <translation>indicador de inicialização desconhecido: valores padrão</translation>
    </message>
    <message>
        <source>unknown parameter id</source>
        <translation>identificador de parâmetro desconhecido</translation>
    </message>
    <message>
        <source>out of range [%1, %2] %3</source>
        <translation>fora da faixa [%1, %2] %3</translation>
    </message>
    <message>
        <source>out of range</source>
        <translation>fora da faixa</translation>
    </message>
    <message>
        <source>not a finite number</source>
        <translation>não é um número finito</translation>
    </message>
    <message>
        <source>not allowed while armed (disarm first)</source>
        <translation>não permitido enquanto armado (desarme primeiro)</translation>
    </message>
    <message>
        <source>must be an integer</source>
        <translation>deve ser um inteiro</translation>
    </message>
    <message>
        <source>busy: a previous change has not taken effect yet</source>
        <translation>ocupado: uma alteração anterior ainda não entrou em vigor</translation>
    </message>
    <message>
        <source>not applied: the group was refused</source>
        <translation>não aplicado: o grupo foi recusado</translation>
    </message>
    <message>
        <source>none</source>
        <translation>nenhuma</translation>
    </message>
    <message>
        <source>the Kalman estimator has no gains for this period (built in for 1 ms and 20 ms; else set kf_period to it and kf_L*, or estimator = 0)</source>
        <translation>o estimador de Kalman não tem ganhos para este período (embutidos para 1 ms e 20 ms; senão defina kf_period com ele e kf_L*, ou estimator = 0)</translation>
    </message>
    <message>
        <source>in range, but not a valid controller with the other values in force</source>
        <translation>dentro da faixa, mas não forma um controlador válido com os outros valores em vigor</translation>
    </message>
    <message>
        <source>refused: the Kalman estimator has no gains for the period of this mode</source>
        <translation>recusado: o estimador de Kalman não tem ganhos para o período deste modo</translation>
    </message>
    <message>
        <source>refused: this mode with the values in force is not a valid controller</source>
        <translation>recusado: este modo, com os valores em vigor, não é um controlador válido</translation>
    </message>
</context>
<context>
    <name>rwp::ui::CompareRuns</name>
    <message>
        <source>%1: the recording holds no samples</source>
        <translation>%1: a gravação não tem amostras</translation>
    </message>
    <message>
        <source>live session</source>
        <translation>sessão ao vivo</translation>
    </message>
    <message>
        <source>%1 not recorded</source>
        <translation>%1 não gravado</translation>
    </message>
</context>
<context>
    <name>rwp::ui::CompareWindow</name>
    <message>
        <source>Compare runs</source>
        <translation>Comparar ensaios</translation>
    </message>
    <message>
        <source>Lay recordings and simulated runs (rwpsim run --csv) over each other. Every run keeps one colour and one line pattern in all three plots.</source>
        <translation>Sobreponha gravações e ensaios simulados (rwpsim run --csv). Cada ensaio mantém uma cor e um padrão de linha nos três gráficos.</translation>
    </message>
    <message>
        <source>Add recordings...</source>
        <translation>Adicionar gravações...</translation>
    </message>
    <message>
        <source>Remove selected</source>
        <translation>Remover selecionadas</translation>
    </message>
    <message>
        <source>Include the live session</source>
        <translation>Incluir a sessão ao vivo</translation>
    </message>
    <message>
        <source>What the plots of the main window hold now, refreshed every second</source>
        <translation>O que os gráficos da janela principal mostram agora, atualizado a cada segundo</translation>
    </message>
    <message>
        <source>Align:</source>
        <translation>Alinhar:</translation>
    </message>
    <message>
        <source>t = 0 at the start of each run</source>
        <translation>t = 0 no início de cada ensaio</translation>
    </message>
    <message>
        <source>t = 0 at the first reference pulse</source>
        <translation>t = 0 no primeiro pulso de referência</translation>
    </message>
    <message>
        <source>Compare: %1</source>
        <translation>Comparar: %1</translation>
    </message>
    <message>
        <source>Not added: %1</source>
        <translation>Não adicionado: %1</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>Add recordings to compare</source>
        <translation>Adicionar gravações para comparar</translation>
    </message>
    <message>
        <source>Recordings (*.csv);;All files (*)</source>
        <translation>Gravações (*.csv);;Todos os arquivos (*)</translation>
    </message>
    <message>
        <source>first pulse at %1 s</source>
        <translation>primeiro pulso em %1 s</translation>
    </message>
    <message>
        <source>no reference pulse</source>
        <translation>sem pulso de referência</translation>
    </message>
    <message>
        <source>%1
%2 samples, %3 s, %4</source>
        <translation>%1
%2 amostras, %3 s, %4</translation>
    </message>
    <message>
        <source>the live session</source>
        <translation>a sessão ao vivo</translation>
    </message>
    <message>
        <source>Add two or more recordings to compare them.</source>
        <translation>Adicione duas ou mais gravações para compará-las.</translation>
    </message>
    <message>
        <source>One run: add another to compare.</source>
        <translation>Um ensaio: adicione outro para comparar.</translation>
    </message>
    <message>
        <source>The runs have the same parameters.</source>
        <translation>Os ensaios têm os mesmos parâmetros.</translation>
    </message>
    <message>
        <source>They differ in: %1</source>
        <translation>Diferem em: %1</translation>
    </message>
    <message>
        <source>%1 has no reference pulse: aligned at its start.</source>
        <translation>%1 não tem pulso de referência: alinhado no seu início.</translation>
    </message>
    <message>
        <source>alpha [%1]</source>
        <translation>alpha [%1]</translation>
    </message>
    <message>
        <source>barrier h(x) or B_d</source>
        <translation>barreira h(x) ou B_d</translation>
    </message>
    <message>
        <source>u [duty]</source>
        <translation>u [ciclo de trabalho]</translation>
    </message>
    <message>
        <source>t since the first reference pulse [s]</source>
        <translation>t desde o primeiro pulso de referência [s]</translation>
    </message>
    <message>
        <source>t since the start of the run [s]</source>
        <translation>t desde o início do ensaio [s]</translation>
    </message>
    <message>
        <source>±alpha_max (safe set limit)</source>
        <translation>±alpha_max (limite do conjunto seguro)</translation>
    </message>
    <message>
        <source>pulses found</source>
        <translation>pulsos encontrados</translation>
    </message>
    <message>
        <source>peak |alpha| [%1]</source>
        <translation>pico de |alpha| [%1]</translation>
    </message>
    <message>
        <source>safety margin alpha_max − peak [%1]</source>
        <translation>margem de segurança alpha_max − pico [%1]</translation>
    </message>
    <message>
        <source>min barrier</source>
        <translation>barreira mínima</translation>
    </message>
    <message>
        <source>time outside the safe set [s]</source>
        <translation>tempo fora do conjunto seguro [s]</translation>
    </message>
    <message>
        <source>peak |u| [duty]</source>
        <translation>pico de |u| [ciclo de trabalho]</translation>
    </message>
    <message>
        <source>time saturated [s]</source>
        <translation>tempo saturado [s]</translation>
    </message>
    <message>
        <source>time the filter changed u [s]</source>
        <translation>tempo em que o filtro alterou u [s]</translation>
    </message>
    <message>
        <source>pulse %1: peak |alpha| [%2]</source>
        <translation>pulso %1: pico de |alpha| [%2]</translation>
    </message>
    <message>
        <source>pulse %1: overshoot [%]</source>
        <translation>pulso %1: sobressinal [%]</translation>
    </message>
    <message>
        <source>pulse %1: settling time [s]</source>
        <translation>pulso %1: tempo de acomodação [s]</translation>
    </message>
    <message>
        <source>not settled</source>
        <translation>não acomodado</translation>
    </message>
    <message>
        <source>%1 could not be written</source>
        <translation>%1 não pôde ser escrito</translation>
    </message>
    <message>
        <source>u steps while the filter acts: mean / p99 [duty]</source>
        <translation>passos de u enquanto o filtro age: média / p99 [duty]</translation>
    </message>
    <message>
        <source>u steps &gt; 0.5 while the filter acts</source>
        <translation>passos de u &gt; 0,5 enquanto o filtro age</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ConnectionBar</name>
    <message>
        <source>Connection</source>
        <translation>Conexão</translation>
    </message>
    <message>
        <source> Port </source>
        <translation> Porta </translation>
    </message>
    <message>
        <source>port, e.g. /dev/ttyACM0</source>
        <translation>porta, p. ex. /dev/ttyACM0</translation>
    </message>
    <message>
        <source>Serial ports (Teensy first); type any path, e.g. a PTY of rwp-fw-sil</source>
        <translation>Portas seriais (Teensy primeiro); digite qualquer caminho, p. ex. um PTY do rwp-fw-sil</translation>
    </message>
    <message>
        <source>Look for serial ports again (F5)</source>
        <translation>Procurar portas seriais novamente (F5)</translation>
    </message>
    <message>
        <source>Connect</source>
        <translation>Conectar</translation>
    </message>
    <message>
        <source>Connect to the controller on this port</source>
        <translation>Conectar ao controlador nesta porta</translation>
    </message>
    <message>
        <source>Demo</source>
        <translation>Demo</translation>
    </message>
    <message>
        <source>Offline demo: the simulated plant runs the same controller (Ctrl+D)</source>
        <translation>Demonstração offline: a planta simulada roda o mesmo controlador (Ctrl+D)</translation>
    </message>
    <message>
        <source>  no firmware</source>
        <translation>  sem firmware</translation>
    </message>
    <message>
        <source>Record to an automatic file name in the recording folder (Ctrl+R)</source>
        <translation>Gravar em um arquivo de nome automático na pasta de gravações (Ctrl+R)</translation>
    </message>
    <message>
        <source> not recording </source>
        <translation> sem gravação </translation>
    </message>
    <message>
        <source>Disconnect</source>
        <translation>Desconectar</translation>
    </message>
    <message>
        <source>Stop demo</source>
        <translation>Parar demo</translation>
    </message>
    <message>
        <source>Stop the demo to connect to a controller</source>
        <translation>Pare a demo para conectar a um controlador</translation>
    </message>
    <message>
        <source>Close the recording to connect to a controller</source>
        <translation>Feche a gravação para conectar a um controlador</translation>
    </message>
    <message>
        <source>■ Stop</source>
        <translation>■ Parar</translation>
    </message>
    <message>
        <source>● Record</source>
        <translation>● Gravar</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ControlPanel</name>
    <message>
        <source>Preset</source>
        <translation>Predefinição</translation>
    </message>
    <message>
        <source>paper scenario...</source>
        <translation>cenário do artigo...</translation>
    </message>
    <message>
        <source>Load</source>
        <translation>Carregar</translation>
    </message>
    <message>
        <source>Fill the fields with the preset (shown as edits; nothing is sent)</source>
        <translation>Preencher os campos com a predefinição (mostrados como edições; nada é enviado)</translation>
    </message>
    <message>
        <source>Apply all</source>
        <translation>Aplicar tudo</translation>
    </message>
    <message>
        <source>Send every edited group, the selected mode and the reference (Ctrl+Return)</source>
        <translation>Enviar todos os grupos editados, o modo escolhido e a referência (Ctrl+Return)</translation>
    </message>
    <message>
        <source>Save to board</source>
        <translation>Salvar na placa</translation>
    </message>
    <message>
        <source>Store the values in force on the board, so it starts with them after a power cycle (only while the motor is off)</source>
        <translation>Guardar na placa os valores em vigor, para que ela inicie com eles após desligar e religar (só com o motor desligado)</translation>
    </message>
    <message>
        <source>Restore defaults</source>
        <translation>Restaurar padrões</translation>
    </message>
    <message>
        <source>Put every parameter back to its default now and forget the values saved on the board (only while the motor is off)</source>
        <translation>Voltar agora todos os parâmetros ao valor padrão e apagar os valores salvos na placa (só com o motor desligado)</translation>
    </message>
    <message>
        <source>edited</source>
        <translation>editado</translation>
    </message>
    <message>
        <source>waiting</source>
        <translation>aguardando</translation>
    </message>
    <message>
        <source>invalid</source>
        <translation>inválido</translation>
    </message>
    <message>
        <source>refused</source>
        <translation>recusado</translation>
    </message>
    <message>
        <source>in force</source>
        <translation>em vigor</translation>
    </message>
    <message>
        <source>Control mode</source>
        <translation>Modo de controle</translation>
    </message>
    <message>
        <source>LQR only</source>
        <translation>Só LQR</translation>
    </message>
    <message>
        <source>+ continuous CBF</source>
        <translation>+ CBF contínua</translation>
    </message>
    <message>
        <source>+ discrete CBF</source>
        <translation>+ CBF discreta</translation>
    </message>
    <message>
        <source>%1 (Alt+%2): switches at once while running</source>
        <translation>%1 (Alt+%2): troca na hora, mesmo em operação</translation>
    </message>
    <message>
        <source>in force: unknown</source>
        <translation>em vigor: desconhecido</translation>
    </message>
    <message>
        <source>Safety filter (CBF)</source>
        <translation>Filtro de segurança (CBF)</translation>
    </message>
    <message>
        <source>Gains</source>
        <translation>Ganhos</translation>
    </message>
    <message>
        <source>Timing</source>
        <translation>Temporização</translation>
    </message>
    <message>
        <source>Limits and QP</source>
        <translation>Limites e QP</translation>
    </message>
    <message>
        <source>as printed (eqs. 30, 35)</source>
        <translation>do artigo (eqs. 30, 35)</translation>
    </message>
    <message>
        <source>designed from Q, R</source>
        <translation>projetados a partir de Q, R</translation>
    </message>
    <message>
        <source>alpha</source>
        <translation>alpha</translation>
    </message>
    <message>
        <source>alpha_dot</source>
        <translation>alpha_dot</translation>
    </message>
    <message>
        <source>theta_dot</source>
        <translation>theta_dot</translation>
    </message>
    <message>
        <source>input R</source>
        <translation>entrada R</translation>
    </message>
    <message>
        <source>continuous Q, R</source>
        <translation>contínuo Q, R</translation>
    </message>
    <message>
        <source>LQR weights of the continuous design (eq. 29): larger Q entries hold that state closer to 0, larger R uses less input</source>
        <translation>Pesos LQR do projeto contínuo (eq. 29): entradas maiores de Q mantêm esse estado mais perto de 0, R maior usa menos entrada</translation>
    </message>
    <message>
        <source>discrete Qd, Rd</source>
        <translation>discreto Qd, Rd</translation>
    </message>
    <message>
        <source>LQR weights of the discrete design at Ts (eq. 34)</source>
        <translation>Pesos LQR do projeto discreto em Ts (eq. 34)</translation>
    </message>
    <message>
        <source>continuous %1, eq. (29); &gt; 0</source>
        <translation>contínuo %1, eq. (29); &gt; 0</translation>
    </message>
    <message>
        <source>discrete %1, eq. (34); &gt; 0</source>
        <translation>discreto %1, eq. (34); &gt; 0</translation>
    </message>
    <message>
        <source>Fill gains</source>
        <translation>Preencher ganhos</translation>
    </message>
    <message>
        <source>Compute K (CARE) and K_d (DARE at Ts) from the weights, or take the printed gains, and show them as edits</source>
        <translation>Calcular K (CARE) e K_d (DARE em Ts) a partir dos pesos, ou usar os ganhos do artigo, e mostrá-los como edições</translation>
    </message>
    <message>
        <source>weights must be numbers &gt; 0</source>
        <translation>os pesos devem ser números &gt; 0</translation>
    </message>
    <message>
        <source>design failed: %1</source>
        <translation>o projeto falhou: %1</translation>
    </message>
    <message>
        <source>%1 has no safety filter; these take effect in a CBF mode.</source>
        <translation>%1 não tem filtro de segurança; estes valem em um modo com CBF.</translation>
    </message>
    <message>
        <source>the discrete gains Kd are used only in the discrete CBF mode.</source>
        <translation>os ganhos discretos Kd só são usados no modo CBF discreta.</translation>
    </message>
    <message>
        <source>gamma_d belongs to the discrete CBF mode.</source>
        <translation>gamma_d pertence ao modo CBF discreta.</translation>
    </message>
    <message>
        <source>gamma, c1 and c2 belong to the continuous barrier h(x).</source>
        <translation>gamma, c1 e c2 pertencem à barreira contínua h(x).</translation>
    </message>
    <message>
        <source>the continuous gains K are not used in the discrete CBF mode.</source>
        <translation>os ganhos contínuos K não são usados no modo CBF discreta.</translation>
    </message>
    <message>
        <source>preset mode selected, not applied</source>
        <translation>modo da predefinição escolhido, não aplicado</translation>
    </message>
    <message>
        <source>in force: %1</source>
        <translation>em vigor: %1</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>desconhecido</translation>
    </message>
    <message>
        <source>in force: &lt;b&gt;%1&lt;/b&gt;</source>
        <translation>em vigor: &lt;b&gt;%1&lt;/b&gt;</translation>
    </message>
    <message>
        <source>switching to %1...</source>
        <translation>trocando para %1...</translation>
    </message>
    <message>
        <source>saving the parameters in force on the board...</source>
        <translation>salvando na placa os parâmetros em vigor...</translation>
    </message>
    <message>
        <source>restoring the default parameters on the board...</source>
        <translation>restaurando na placa os parâmetros padrão...</translation>
    </message>
    <message>
        <source>saved to the board: it will start with these values</source>
        <translation>salvo na placa: ela iniciará com estes valores</translation>
    </message>
    <message>
        <source>defaults restored on the board (saved values erased); the fields show the values read back</source>
        <translation>padrões restaurados na placa (valores salvos apagados); os campos mostram os valores lidos de volta</translation>
    </message>
    <message>
        <source>%1 failed: %2</source>
        <translation>%1 falhou: %2</translation>
    </message>
    <message>
        <source>save to board</source>
        <translation>salvar na placa</translation>
    </message>
    <message>
        <source>restore defaults</source>
        <translation>restaurar padrões</translation>
    </message>
    <message>
        <source>mode: %1</source>
        <translation>modo: %1</translation>
    </message>
    <message>
        <source>refused: %1</source>
        <translation>recusado: %1</translation>
    </message>
    <message>
        <source>mode refused: %1</source>
        <translation>modo recusado: %1</translation>
    </message>
    <message>
        <source>preset %1 loaded: review, then Apply all</source>
        <translation>predefinição %1 carregada: revise e depois Aplicar tudo</translation>
    </message>
    <message>
        <source>not connected</source>
        <translation>não conectado</translation>
    </message>
    <message>
        <source>Velocity estimator</source>
        <translation>Estimador de velocidade</translation>
    </message>
    <message>
        <source>Send reference</source>
        <translation>Enviar referência</translation>
    </message>
    <message>
        <source>Start the program of the Reference alpha_ref editor (below the gains) now</source>
        <translation>Iniciar agora o programa do editor Referência alpha_ref (abaixo dos ganhos)</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ExperimentDialog</name>
    <message>
        <source>Run an experiment</source>
        <translation>Executar um experimento</translation>
    </message>
    <message>
        <source>No experiment chosen.</source>
        <translation>Nenhum experimento escolhido.</translation>
    </message>
    <message>
        <source>Open experiment...</source>
        <translation>Abrir experimento...</translation>
    </message>
    <message>
        <source>folder for the recordings and the report</source>
        <translation>pasta para as gravações e o relatório</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>Procurar...</translation>
    </message>
    <message>
        <source>Save to:</source>
        <translation>Salvar em:</translation>
    </message>
    <message>
        <source>student or group name, printed on the report</source>
        <translation>nome do aluno ou do grupo, impresso no relatório</translation>
    </message>
    <message>
        <source>Student / group:</source>
        <translation>Aluno / grupo:</translation>
    </message>
    <message>
        <source>Steps (the one in force is highlighted):</source>
        <translation>Passos (o que está em vigor fica destacado):</translation>
    </message>
    <message>
        <source>%p %</source>
        <translation>%p %</translation>
    </message>
    <message>
        <source>Run</source>
        <translation>Executar</translation>
    </message>
    <message>
        <source>Not started: %1</source>
        <translation>Não iniciado: %1</translation>
    </message>
    <message>
        <source>STOP (disarm, end the run)</source>
        <translation>PARAR (desarmar, encerrar o ensaio)</translation>
    </message>
    <message>
        <source>Write lab report</source>
        <translation>Gerar relatório</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>Fechar</translation>
    </message>
    <message>
        <source>the link was changed</source>
        <translation>o enlace foi alterado</translation>
    </message>
    <message>
        <source>an experiment is running</source>
        <translation>um experimento está em execução</translation>
    </message>
    <message>
        <source>Cannot use this experiment: %1</source>
        <translation>Não é possível usar este experimento: %1</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>%1
%2 steps, at least %3 s of run time.</source>
        <translation>%1
%2 passos, pelo menos %3 s de ensaio.</translation>
    </message>
    <message>
        <source>%1. %2</source>
        <translation>%1. %2</translation>
    </message>
    <message>
        <source>%1
%2, line %3</source>
        <translation>%1
%2, linha %3</translation>
    </message>
    <message>
        <source>Ready: %1 steps. Run starts them on the board; STOP ends the run at once.</source>
        <translation>Pronto: %1 passos. Executar envia os passos à placa; PARAR encerra o ensaio na hora.</translation>
    </message>
    <message>
        <source>experiment not started: %1</source>
        <translation>experimento não iniciado: %1</translation>
    </message>
    <message>
        <source>no experiment chosen</source>
        <translation>nenhum experimento escolhido</translation>
    </message>
    <message>
        <source>it is running already</source>
        <translation>já está em execução</translation>
    </message>
    <message>
        <source>connect to a board or start the demo first</source>
        <translation>conecte a uma placa ou inicie a demo primeiro</translation>
    </message>
    <message>
        <source>a replayed recording cannot run an experiment</source>
        <translation>uma gravação reproduzida não pode executar um experimento</translation>
    </message>
    <message>
        <source>Step %1 of %2: %3  (run time %4 s)</source>
        <translation>Passo %1 de %2: %3  (tempo de ensaio %4 s)</translation>
    </message>
    <message>
        <source>experiment: recording %1</source>
        <translation>experimento: gravando %1</translation>
    </message>
    <message>
        <source>Stopping: %1. Disarming the board...</source>
        <translation>Parando: %1. Desarmando a placa...</translation>
    </message>
    <message>
        <source>Running...</source>
        <translation>Executando...</translation>
    </message>
    <message>
        <source>experiment %1 started, recordings into %2</source>
        <translation>experimento %1 iniciado, gravações em %2</translation>
    </message>
    <message>
        <source>the board is disarmed</source>
        <translation>a placa está desarmada</translation>
    </message>
    <message>
        <source>the disarm was not confirmed: the board stops by its own link timeout</source>
        <translation>o desarme não foi confirmado: a placa para pelo seu próprio tempo limite de enlace</translation>
    </message>
    <message>
        <source>Completed: %1 recordings in %2; %3. Write lab report makes report.html and report.pdf.</source>
        <translation>Concluído: %1 gravações em %2; %3. Gerar relatório cria report.html e report.pdf.</translation>
    </message>
    <message>
        <source>Aborted: %1. %2 complete recordings, the last one closed with its rows so far; %3.</source>
        <translation>Abortado: %1. %2 gravações completas, a última fechada com as linhas obtidas até então; %3.</translation>
    </message>
    <message>
        <source>experiment %1: %2</source>
        <translation>experimento %1: %2</translation>
    </message>
    <message>
        <source>completed</source>
        <translation>concluído</translation>
    </message>
    <message>
        <source>No run to report on yet.</source>
        <translation>Ainda não há ensaio para o relatório.</translation>
    </message>
    <message>
        <source>Report not written: %1</source>
        <translation>Relatório não escrito: %1</translation>
    </message>
    <message>
        <source>Report written: %1</source>
        <translation>Relatório escrito: %1</translation>
    </message>
    <message>
        <source> and </source>
        <translation> e </translation>
    </message>
    <message>
        <source>report written: %1</source>
        <translation>relatório escrito: %1</translation>
    </message>
    <message>
        <source>Open an experiment</source>
        <translation>Abrir um experimento</translation>
    </message>
    <message>
        <source>Experiments (*.json);;All files (*)</source>
        <translation>Experimentos (*.json);;Todos os arquivos (*)</translation>
    </message>
    <message>
        <source>Folder for the recordings and the report</source>
        <translation>Pasta para as gravações e o relatório</translation>
    </message>
    <message>
        <source>Start the steps on the board</source>
        <translation>Iniciar os passos na placa</translation>
    </message>
    <message>
        <source>Choose an experiment and connect a board (or the demo)</source>
        <translation>Escolha um experimento e conecte uma placa (ou a demo)</translation>
    </message>
    <message>
        <source>Open an experiment file, choose a folder, then Run.</source>
        <translation>Abra um arquivo de experimento, escolha uma pasta e clique em Executar.</translation>
    </message>
    <message>
        <source>Open an experiment file (the shipped labs are in %1), choose a folder, then Run.</source>
        <translation>Abra um arquivo de experimento (os do laboratório estão em %1), escolha uma pasta e clique em Executar.</translation>
    </message>
</context>
<context>
    <name>rwp::ui::FirmwareDialog</name>
    <message>
        <source>Update the board&apos;s firmware</source>
        <translation>Atualizar o firmware da placa</translation>
    </message>
    <message>
        <source>Writes a new firmware image to the Teensy 3.2 over USB, then reconnects and checks that the board runs it. The board is disarmed and the motor stays off while it is written.</source>
        <translation>Grava uma nova imagem de firmware no Teensy 3.2 pela USB, depois reconecta e confere se a placa a executa. A placa é desarmada e o motor fica desligado durante a gravação.</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>Procurar...</translation>
    </message>
    <message>
        <source>Image</source>
        <translation>Imagem</translation>
    </message>
    <message>
        <source>the Teensy&apos;s USB serial port (found by its USB ids)</source>
        <translation>a porta serial USB do Teensy (encontrada pelos seus ids USB)</translation>
    </message>
    <message>
        <source>Board</source>
        <translation>Placa</translation>
    </message>
    <message>
        <source>Loader</source>
        <translation>Gravador</translation>
    </message>
    <message>
        <source>Choose the image, then Update.</source>
        <translation>Escolha a imagem e clique em Atualizar.</translation>
    </message>
    <message>
        <source>Update</source>
        <translation>Atualizar</translation>
    </message>
    <message>
        <source>Waiting for the Teensy&apos;s bootloader. If nothing happens within a few seconds, press the button on the Teensy once.</source>
        <translation>Aguardando o bootloader do Teensy. Se nada acontecer em alguns segundos, aperte uma vez o botão do Teensy.</translation>
    </message>
    <message>
        <source>Writing the image: do not unplug the board.</source>
        <translation>Gravando a imagem: não desconecte a placa.</translation>
    </message>
    <message>
        <source>Written. Waiting for the board to come back...</source>
        <translation>Gravado. Aguardando a placa voltar...</translation>
    </message>
    <message>
        <source>Close</source>
        <translation>Fechar</translation>
    </message>
    <message>
        <source>Done: the board runs %1.</source>
        <translation>Pronto: a placa executa %1.</translation>
    </message>
    <message>
        <source>Firmware image</source>
        <translation>Imagem de firmware</translation>
    </message>
    <message>
        <source>Intel HEX (*.hex)</source>
        <translation>Intel HEX (*.hex)</translation>
    </message>
    <message>
        <source>No image: the packaged one is not installed; choose a .hex file.</source>
        <translation>Sem imagem: a do pacote não está instalada; escolha um arquivo .hex.</translation>
    </message>
    <message>
        <source>RWP Bench firmware %1, %2 bytes</source>
        <translation>Firmware RWP Bench %1, %2 bytes</translation>
    </message>
    <message>
        <source>Refused: %1</source>
        <translation>Recusada: %1</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Cancelar</translation>
    </message>
</context>
<context>
    <name>rwp::ui::HelpBrowser</name>
    <message>
        <source>RWP Bench guide</source>
        <translation>Guia do RWP Bench</translation>
    </message>
    <message>
        <source>Back</source>
        <translation>Voltar</translation>
    </message>
    <message>
        <source>The guide is not installed: looked for %1.</source>
        <translation>O guia não está instalado: procurado em %1.</translation>
    </message>
</context>
<context>
    <name>rwp::ui::LabTools</name>
    <message>
        <source>Measurements</source>
        <translation>Medições</translation>
    </message>
    <message>
        <source>at A</source>
        <translation>em A</translation>
    </message>
    <message>
        <source>at B</source>
        <translation>em B</translation>
    </message>
    <message>
        <source>B − A</source>
        <translation>B − A</translation>
    </message>
    <message>
        <source>A/B cursors</source>
        <translation>Cursores A/B</translation>
    </message>
    <message>
        <source>Export as CSV...</source>
        <translation>Exportar como CSV...</translation>
    </message>
    <message>
        <source>Export the pulse metrics</source>
        <translation>Exportar as métricas dos pulsos</translation>
    </message>
    <message>
        <source>CSV (*.csv)</source>
        <translation>CSV (*.csv)</translation>
    </message>
    <message>
        <source>Pulse metrics</source>
        <translation>Métricas por pulso</translation>
    </message>
    <message>
        <source>&amp;Compare runs...</source>
        <translation>&amp;Comparar ensaios...</translation>
    </message>
    <message>
        <source>Lay recordings, simulated runs and the live session over each other</source>
        <translation>Sobrepor gravações, ensaios simulados e a sessão ao vivo</translation>
    </message>
    <message>
        <source>Lab &amp;report from recordings...</source>
        <translation>&amp;Relatório do laboratório a partir de gravações...</translation>
    </message>
    <message>
        <source>One HTML and one PDF file with the figures, metrics and parameters of the recordings</source>
        <translation>Um arquivo HTML e um PDF com as figuras, métricas e parâmetros das gravações</translation>
    </message>
    <message>
        <source>E&amp;xperiment</source>
        <translation>E&amp;xperimento</translation>
    </message>
    <message>
        <source>&amp;Run...</source>
        <translation>&amp;Executar...</translation>
    </message>
    <message>
        <source>A/B &amp;cursors (click: A, Shift+click: B)</source>
        <translation>&amp;Cursores A/B (clique: A, Shift+clique: B)</translation>
    </message>
    <message>
        <source>Per-pulse metrics appear here as each reference pulse finishes.</source>
        <translation>As métricas por pulso aparecem aqui à medida que cada pulso de referência termina.</translation>
    </message>
    <message>
        <source>%1 pulses finished. Settling band ±%2 %3 around the reference; margin against alpha_max = %4 %3. A pulse&apos;s window lasts until the next pulse starts.</source>
        <translation>%1 pulsos concluídos. Faixa de acomodação ±%2 %3 em torno da referência; margem em relação a alpha_max = %4 %3. A janela de um pulso dura até o próximo pulso começar.</translation>
    </message>
    <message>
        <source>Compare runs</source>
        <translation>Comparar ensaios</translation>
    </message>
    <message>
        <source>Experiment</source>
        <translation>Experimento</translation>
    </message>
    <message>
        <source>application</source>
        <translation>aplicativo</translation>
    </message>
    <message>
        <source>Report not written: %1</source>
        <translation>Relatório não escrito: %1</translation>
    </message>
    <message>
        <source>Report written: %1 and %2</source>
        <translation>Relatório escrito: %1 e %2</translation>
    </message>
    <message>
        <source>Recordings for the lab report</source>
        <translation>Gravações para o relatório do laboratório</translation>
    </message>
    <message>
        <source>Recordings (*.csv)</source>
        <translation>Gravações (*.csv)</translation>
    </message>
    <message>
        <source>Lab report</source>
        <translation>Relatório do laboratório</translation>
    </message>
    <message>
        <source>Student or group name:</source>
        <translation>Nome do aluno ou do grupo:</translation>
    </message>
    <message>
        <source>Save the lab report</source>
        <translation>Salvar o relatório do laboratório</translation>
    </message>
    <message>
        <source>HTML (*.html)</source>
        <translation>HTML (*.html)</translation>
    </message>
    <message>
        <source>alpha (pendulum)</source>
        <translation>alpha (pêndulo)</translation>
    </message>
    <message>
        <source>alpha_ref (reference)</source>
        <translation>alpha_ref (referência)</translation>
    </message>
    <message>
        <source>B_d (margin)</source>
        <translation>B_d (margem)</translation>
    </message>
    <message>
        <source>h(x) (margin)</source>
        <translation>h(x) (margem)</translation>
    </message>
    <message>
        <source>u (to the motor)</source>
        <translation>u (para o motor)</translation>
    </message>
    <message>
        <source>duty</source>
        <translation>ciclo de trabalho</translation>
    </message>
    <message>
        <source>u_nom (LQR alone)</source>
        <translation>u_nom (só o LQR)</translation>
    </message>
    <message>
        <source>theta_dot (wheel)</source>
        <translation>theta_dot (roda)</translation>
    </message>
    <message>
        <source>filter changed u</source>
        <translation>filtro alterou u</translation>
    </message>
    <message>
        <source>1 = yes</source>
        <translation>1 = sim</translation>
    </message>
    <message>
        <source>%1 [%2]</source>
        <translation>%1 [%2]</translation>
    </message>
    <message>
        <source>A/B cursors are off: View &gt; A/B cursors (Ctrl+K) turns them on.</source>
        <translation>Os cursores A/B estão desligados: Exibir &gt; Cursores A/B (Ctrl+K) os liga.</translation>
    </message>
    <message>
        <source>Click a plot to place cursor A, Shift+click to place cursor B; drag a cursor line to move it.</source>
        <translation>Clique em um gráfico para colocar o cursor A, Shift+clique para colocar o cursor B; arraste a linha de um cursor para movê-lo.</translation>
    </message>
    <message>
        <source>A at %1 s</source>
        <translation>A em %1 s</translation>
    </message>
    <message>
        <source>A not set (click)</source>
        <translation>A não definido (clique)</translation>
    </message>
    <message>
        <source>B at %1 s</source>
        <translation>B em %1 s</translation>
    </message>
    <message>
        <source>B not set (Shift+click)</source>
        <translation>B não definido (Shift+clique)</translation>
    </message>
    <message>
        <source>%1,  %2</source>
        <translation>%1,  %2</translation>
    </message>
    <message>
        <source>,  Δt = B − A = %1 s</source>
        <translation>,  Δt = B − A = %1 s</translation>
    </message>
    <message>
        <source>  (a cursor outside the data shown reads nothing)</source>
        <translation>  (um cursor fora dos dados mostrados não lê nada)</translation>
    </message>
</context>
<context>
    <name>rwp::ui::MainWindow</name>
    <message>
        <source>Signals</source>
        <translation>Sinais</translation>
    </message>
    <message>
        <source>Phase portrait</source>
        <translation>Retrato de fase</translation>
    </message>
    <message>
        <source>Control</source>
        <translation>Controle</translation>
    </message>
    <message>
        <source>Connect to a controller or start the offline demo to see and change its mode, parameters and reference here.</source>
        <translation>Conecte a um controlador ou inicie a demonstração offline para ver e alterar aqui o modo, os parâmetros e a referência.</translation>
    </message>
    <message>
        <source>Log</source>
        <translation>Registro</translation>
    </message>
    <message>
        <source>Cannot open recording</source>
        <translation>Não foi possível abrir a gravação</translation>
    </message>
    <message>
        <source>The recording cannot be opened: %1</source>
        <translation>A gravação não pode ser aberta: %1</translation>
    </message>
    <message>
        <source>%1 (this program speaks protocol v%2)</source>
        <translation>%1 (este programa usa o protocolo v%2)</translation>
    </message>
    <message>
        <source>link %1: %2</source>
        <translation>enlace %1: %2</translation>
    </message>
    <message>
        <source>%1; %2</source>
        <translation>%1; %2</translation>
    </message>
    <message>
        <source>%1
schema 0x%2, %3 parameters, values hash 0x%4
via %5</source>
        <translation>%1
esquema 0x%2, %3 parâmetros, hash dos valores 0x%4
via %5</translation>
    </message>
    <message>
        <source>ok</source>
        <translation>ok</translation>
    </message>
    <message>
        <source>STOP: disarm sent</source>
        <translation>PARAR: desarme enviado</translation>
    </message>
    <message>
        <source>--replay %1: %2</source>
        <translation>--replay %1: %2</translation>
    </message>
    <message>
        <source> last: %1 </source>
        <translation> última: %1 </translation>
    </message>
    <message>
        <source>Run summary</source>
        <translation>Resumo do ensaio</translation>
    </message>
    <message>
        <source>%1
%2 samples written, %3 dropped</source>
        <translation>%1
%2 amostras gravadas, %3 descartadas</translation>
    </message>
    <message>
        <source>Open recording</source>
        <translation>Abrir gravação</translation>
    </message>
    <message>
        <source>Recordings (*.csv)</source>
        <translation>Gravações (*.csv)</translation>
    </message>
    <message>
        <source>Export visible window</source>
        <translation>Exportar a janela visível</translation>
    </message>
    <message>
        <source>Export whole session</source>
        <translation>Exportar a sessão inteira</translation>
    </message>
    <message>
        <source>CSV (*.csv)</source>
        <translation>CSV (*.csv)</translation>
    </message>
    <message>
        <source>Export failed</source>
        <translation>A exportação falhou</translation>
    </message>
    <message>
        <source>could not write %1 (phase portrait: .png or .pdf)</source>
        <translation>não foi possível gravar %1 (retrato de fase: .png ou .pdf)</translation>
    </message>
    <message>
        <source>PNG image (*.png);;PDF document (*.pdf)</source>
        <translation>Imagem PNG (*.png);;Documento PDF (*.pdf)</translation>
    </message>
    <message>
        <source>;;SVG drawing (*.svg)</source>
        <translation>;;Desenho SVG (*.svg)</translation>
    </message>
    <message>
        <source>Save plot</source>
        <translation>Salvar gráfico</translation>
    </message>
    <message>
        <source>Save failed</source>
        <translation>Falha ao salvar</translation>
    </message>
    <message>
        <source>saved plot %1</source>
        <translation>gráfico salvo em %1</translation>
    </message>
    <message>
        <source>Recording folder</source>
        <translation>Pasta de gravações</translation>
    </message>
    <message>
        <source>recordings go to %1</source>
        <translation>as gravações vão para %1</translation>
    </message>
    <message>
        <source>STOP: disarm now</source>
        <translation>PARAR: desarmar agora</translation>
    </message>
    <message>
        <source>arm / disarm / clear fault</source>
        <translation>armar / desarmar / limpar falha</translation>
    </message>
    <message>
        <source>LQR only / + continuous CBF / + discrete CBF</source>
        <translation>só LQR / + CBF contínua / + CBF discreta</translation>
    </message>
    <message>
        <source>apply all edits</source>
        <translation>aplicar todas as edições</translation>
    </message>
    <message>
        <source>record / stop</source>
        <translation>gravar / parar</translation>
    </message>
    <message>
        <source>live / frozen view (data keeps coming)</source>
        <translation>vista ao vivo / congelada (os dados continuam chegando)</translation>
    </message>
    <message>
        <source>signals / phase portrait</source>
        <translation>sinais / retrato de fase</translation>
    </message>
    <message>
        <source>rad / deg</source>
        <translation>rad / graus</translation>
    </message>
    <message>
        <source>show the whole history</source>
        <translation>mostrar todo o histórico</translation>
    </message>
    <message>
        <source>show / hide the legends</source>
        <translation>mostrar / ocultar as legendas</translation>
    </message>
    <message>
        <source>wheel, drag: zoom, pan time; Ctrl+wheel zooms a value axis; double-click: live</source>
        <translation>roda, arrastar: zoom e deslocamento no tempo; Ctrl+roda amplia um eixo de valores; clique duplo: ao vivo</translation>
    </message>
    <message>
        <source>export visible window / whole session as CSV</source>
        <translation>exportar a janela visível / a sessão inteira como CSV</translation>
    </message>
    <message>
        <source>save the plot</source>
        <translation>salvar o gráfico</translation>
    </message>
    <message>
        <source>offline demo</source>
        <translation>demonstração offline</translation>
    </message>
    <message>
        <source>look for ports again</source>
        <translation>procurar portas novamente</translation>
    </message>
    <message>
        <source>the guide</source>
        <translation>o guia</translation>
    </message>
    <message>
        <source>&amp;Language</source>
        <translation>&amp;Idioma</translation>
    </message>
    <message>
        <source>%1 is the language in use.</source>
        <translation>%1 é o idioma em uso.</translation>
    </message>
    <message>
        <source>RWP Bench will speak %1 from its next start.</source>
        <translation>O RWP Bench usará %1 a partir da próxima vez que for aberto.</translation>
    </message>
    <message>
        <source>Language</source>
        <translation>Idioma</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Arquivo</translation>
    </message>
    <message>
        <source>Start offline &amp;demo</source>
        <translation>Iniciar &amp;demonstração offline</translation>
    </message>
    <message>
        <source>Open &amp;recording...</source>
        <translation>Abrir &amp;gravação...</translation>
    </message>
    <message>
        <source>Disconnect</source>
        <translation>Desconectar</translation>
    </message>
    <message>
        <source>Record / stop recording</source>
        <translation>Gravar / parar a gravação</translation>
    </message>
    <message>
        <source>Recording &amp;folder...</source>
        <translation>&amp;Pasta de gravações...</translation>
    </message>
    <message>
        <source>&amp;Export visible window as CSV...</source>
        <translation>&amp;Exportar a janela visível como CSV...</translation>
    </message>
    <message>
        <source>Export whole &amp;session as CSV...</source>
        <translation>Exportar a &amp;sessão inteira como CSV...</translation>
    </message>
    <message>
        <source>&amp;Save plot as PNG/PDF%1...</source>
        <translation>Salvar gráfi&amp;co como PNG/PDF%1...</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>Sa&amp;ir</translation>
    </message>
    <message>
        <source>&amp;Control</source>
        <translation>&amp;Controle</translation>
    </message>
    <message>
        <source>STOP (disarm now)</source>
        <translation>PARAR (desarmar agora)</translation>
    </message>
    <message>
        <source>&amp;Arm</source>
        <translation>&amp;Armar</translation>
    </message>
    <message>
        <source>&amp;Disarm</source>
        <translation>&amp;Desarmar</translation>
    </message>
    <message>
        <source>&amp;Clear fault</source>
        <translation>&amp;Limpar falha</translation>
    </message>
    <message>
        <source>Mode: %1</source>
        <translation>Modo: %1</translation>
    </message>
    <message>
        <source>Apply all edits</source>
        <translation>Aplicar todas as edições</translation>
    </message>
    <message>
        <source>Restore last session&apos;s parameters (as edits)</source>
        <translation>Restaurar os parâmetros da última sessão (como edições)</translation>
    </message>
    <message>
        <source>no saved parameter set</source>
        <translation>nenhum conjunto de parâmetros salvo</translation>
    </message>
    <message>
        <source>Load preset</source>
        <translation>Carregar predefinição</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Exibir</translation>
    </message>
    <message>
        <source>Live / frozen view</source>
        <translation>Vista ao vivo / congelada</translation>
    </message>
    <message>
        <source>&amp;Signals</source>
        <translation>&amp;Sinais</translation>
    </message>
    <message>
        <source>&amp;Phase portrait</source>
        <translation>&amp;Retrato de fase</translation>
    </message>
    <message>
        <source>Toggle rad / deg</source>
        <translation>Alternar rad / graus</translation>
    </message>
    <message>
        <source>Window length</source>
        <translation>Duração da janela</translation>
    </message>
    <message>
        <source>Whole history</source>
        <translation>Todo o histórico</translation>
    </message>
    <message>
        <source>Legends</source>
        <translation>Legendas</translation>
    </message>
    <message>
        <source>&amp;Demo</source>
        <translation>&amp;Demo</translation>
    </message>
    <message>
        <source>Restart the pendulum at alpha0</source>
        <translation>Reiniciar o pêndulo em alpha0</translation>
    </message>
    <message>
        <source>demo: pendulum restarted at alpha0</source>
        <translation>demo: pêndulo reiniciado em alpha0</translation>
    </message>
    <message>
        <source>Pause / resume</source>
        <translation>Pausar / continuar</translation>
    </message>
    <message>
        <source>Single step (while paused)</source>
        <translation>Um passo (em pausa)</translation>
    </message>
    <message>
        <source>Speed %1x</source>
        <translation>Velocidade %1x</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>Aj&amp;uda</translation>
    </message>
    <message>
        <source>&amp;Guide</source>
        <translation>&amp;Guia</translation>
    </message>
    <message>
        <source>Keyboard shortcuts</source>
        <translation>Atalhos de teclado</translation>
    </message>
    <message>
        <source>About RWP Bench</source>
        <translation>Sobre o RWP Bench</translation>
    </message>
    <message>
        <source>&lt;b&gt;RWP Bench %1&lt;/b&gt;&lt;br&gt;protocol v%2&lt;br&gt;Reaction wheel pendulum with LQR and a CBF-QP safety filter (Chinelato et al., 2020).</source>
        <translation>&lt;b&gt;RWP Bench %1&lt;/b&gt;&lt;br&gt;protocolo v%2&lt;br&gt;Pêndulo de roda de reação com LQR e filtro de segurança CBF-QP (Chinelato et al., 2020).</translation>
    </message>
    <message>
        <source>STOP (disarm now)	Esc</source>
        <translation>PARAR (desarmar agora)	Esc</translation>
    </message>
    <message>
        <source>%1 %2 (%3), protocol v%4</source>
        <translation>%1 %2 (%3), protocolo v%4</translation>
    </message>
    <message>
        <source>firmware updated on %1</source>
        <translation>firmware atualizado em %1</translation>
    </message>
    <message>
        <source>the Teensy</source>
        <translation>o Teensy</translation>
    </message>
    <message>
        <source>firmware not updated</source>
        <translation>firmware não atualizado</translation>
    </message>
    <message>
        <source>&amp;Board</source>
        <translation>&amp;Placa</translation>
    </message>
    <message>
        <source>&amp;Update firmware...</source>
        <translation>&amp;Atualizar firmware...</translation>
    </message>
    <message>
        <source> ⚠ %1 ended at the link loss </source>
        <translation> ⚠ %1 encerrada na perda do enlace </translation>
    </message>
    <message>
        <source>%1
ended at the link loss: another board or boot answered after it (%2); nothing of it was appended</source>
        <translation>%1
encerrada na perda do enlace: depois dela respondeu outra placa ou outra inicialização (%2); nada dela foi acrescentado</translation>
    </message>
    <message>
        <source>the safety filter is holding the pendulum away from the reference (it changed u in %1 % of the last 2 s; alpha - alpha_ref = %2 %3)</source>
        <translation>o filtro de segurança está mantendo o pêndulo longe da referência (alterou u em %1 % dos últimos 2 s; alpha - alpha_ref = %2 %3)</translation>
    </message>
</context>
<context>
    <name>rwp::ui::MetricsTable</name>
    <message>
        <source>pulse</source>
        <translation>pulso</translation>
    </message>
    <message>
        <source>reference pulse number, or the whole run</source>
        <translation>número do pulso de referência, ou o ensaio inteiro</translation>
    </message>
    <message>
        <source>starts [s]</source>
        <translation>início [s]</translation>
    </message>
    <message>
        <source>time the pulse (or the run) starts</source>
        <translation>instante em que o pulso (ou o ensaio) começa</translation>
    </message>
    <message>
        <source>amplitude [%1]</source>
        <translation>amplitude [%1]</translation>
    </message>
    <message>
        <source>reference step of the pulse</source>
        <translation>degrau de referência do pulso</translation>
    </message>
    <message>
        <source>peak |alpha| [%1]</source>
        <translation>pico |alpha| [%1]</translation>
    </message>
    <message>
        <source>largest |alpha| in the pulse&apos;s window</source>
        <translation>maior |alpha| na janela do pulso</translation>
    </message>
    <message>
        <source>margin [%1]</source>
        <translation>margem [%1]</translation>
    </message>
    <message>
        <source>alpha_max - peak |alpha|; negative: the safe set was left</source>
        <translation>alpha_max - pico de |alpha|; negativo: o conjunto seguro foi deixado</translation>
    </message>
    <message>
        <source>overshoot [%]</source>
        <translation>sobressinal [%]</translation>
    </message>
    <message>
        <source>how far alpha went beyond the reference, relative to the amplitude</source>
        <translation>quanto alpha passou além da referência, relativo à amplitude</translation>
    </message>
    <message>
        <source>settling [s]</source>
        <translation>acomodação [s]</translation>
    </message>
    <message>
        <source>time until alpha stays within the band around the reference</source>
        <translation>tempo até alpha ficar dentro da faixa em torno da referência</translation>
    </message>
    <message>
        <source>min barrier</source>
        <translation>barreira mín.</translation>
    </message>
    <message>
        <source>smallest h(x) or B_d; below 0 is outside the safe set</source>
        <translation>menor h(x) ou B_d; abaixo de 0 está fora do conjunto seguro</translation>
    </message>
    <message>
        <source>unsafe [s]</source>
        <translation>inseguro [s]</translation>
    </message>
    <message>
        <source>time outside the safe set (barrier &lt; 0)</source>
        <translation>tempo fora do conjunto seguro (barreira &lt; 0)</translation>
    </message>
    <message>
        <source>peak |u| [duty]</source>
        <translation>pico |u| [ciclo]</translation>
    </message>
    <message>
        <source>largest motor command</source>
        <translation>maior comando do motor</translation>
    </message>
    <message>
        <source>saturated [s]</source>
        <translation>saturado [s]</translation>
    </message>
    <message>
        <source>time at the limit u_max</source>
        <translation>tempo no limite u_max</translation>
    </message>
    <message>
        <source>filter on [s]</source>
        <translation>filtro ativo [s]</translation>
    </message>
    <message>
        <source>time the safety filter changed u</source>
        <translation>tempo em que o filtro de segurança alterou u</translation>
    </message>
    <message>
        <source>%1 (running)</source>
        <translation>%1 (em andamento)</translation>
    </message>
    <message>
        <source>not settled</source>
        <translation>não acomodado</translation>
    </message>
    <message>
        <source>whole run (%1 pulses)</source>
        <translation>ensaio inteiro (%1 pulsos)</translation>
    </message>
    <message>
        <source>%1 could not be written: %2</source>
        <translation>%1 não pôde ser escrito: %2</translation>
    </message>
    <message>
        <source>u steps while the filter acts: mean / p99 [duty]</source>
        <translation>passos de u enquanto o filtro age: média / p99 [duty]</translation>
    </message>
    <message>
        <source>|u_k - u_k-1| between controller ticks of which one had the barrier active (the active ticks plus one either side): mean and 99th percentile; a smooth filter keeps them small</source>
        <translation>|u_k - u_k-1| entre passos do controlador dos quais um teve a barreira ativa (os passos ativos mais um de cada lado): média e percentil 99; um filtro suave os mantém pequenos</translation>
    </message>
    <message>
        <source>u steps &gt; 0.5</source>
        <translation>passos de u &gt; 0,5</translation>
    </message>
    <message>
        <source>steps larger than half the range while the filter acts (a 6 V swing per tick at 12 V: bang-bang)</source>
        <translation>passos maiores que metade da faixa enquanto o filtro age (uma variação de 6 V por passo a 12 V: bang-bang)</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ParamChoice</name>
    <message>
        <source>unknown</source>
        <translation>desconhecido</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ParamField</name>
    <message>
        <source>unknown</source>
        <translation>desconhecido</translation>
    </message>
    <message>
        <source>empty</source>
        <translation>vazio</translation>
    </message>
    <message>
        <source>not a number</source>
        <translation>não é um número</translation>
    </message>
    <message>
        <source>out of range %1</source>
        <translation>fora da faixa %1</translation>
    </message>
    <message>
        <source>must be a whole number</source>
        <translation>deve ser um número inteiro</translation>
    </message>
    <message>
        <source>readback %1 differs from the request</source>
        <translation>o valor lido de volta %1 difere do pedido</translation>
    </message>
    <message>
        <source>no readback</source>
        <translation>sem leitura de volta</translation>
    </message>
    <message>
        <source>range: %1</source>
        <translation>faixa: %1</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;i&gt;Click the ? next to the name for the guide (F1).&lt;/i&gt;</source>
        <translation>&lt;br&gt;&lt;i&gt;Clique no ? ao lado do nome para abrir o guia (F1).&lt;/i&gt;</translation>
    </message>
    <message>
        <source>&lt;br&gt;whole numbers only</source>
        <translation>&lt;br&gt;somente números inteiros</translation>
    </message>
    <message>
        <source>&lt;br&gt;can only change while disarmed</source>
        <translation>&lt;br&gt;só pode mudar com o sistema desarmado</translation>
    </message>
    <message>
        <source>&lt;br&gt;in force: %1</source>
        <translation>&lt;br&gt;em vigor: %1</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;i&gt;edited, not applied yet&lt;/i&gt;</source>
        <translation>&lt;br&gt;&lt;i&gt;editado, ainda não aplicado&lt;/i&gt;</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;span style=&apos;color:#b71c1c&apos;&gt;invalid: %1&lt;/span&gt;</source>
        <translation>&lt;br&gt;&lt;span style=&apos;color:#b71c1c&apos;&gt;inválido: %1&lt;/span&gt;</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;i&gt;sent, waiting for the readback&lt;/i&gt;</source>
        <translation>&lt;br&gt;&lt;i&gt;enviado, aguardando a leitura de volta&lt;/i&gt;</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;span style=&apos;color:#b71c1c&apos;&gt;refused: %1&lt;/span&gt;</source>
        <translation>&lt;br&gt;&lt;span style=&apos;color:#b71c1c&apos;&gt;recusado: %1&lt;/span&gt;</translation>
    </message>
    <message>
        <source>not a finite number</source>
        <translation>não é um número finito</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ParamGroupBox</name>
    <message>
        <source>Apply</source>
        <translation>Aplicar</translation>
    </message>
    <message>
        <source>Send the edited values of this group as one atomic write</source>
        <translation>Enviar os valores editados deste grupo em uma única escrita atômica</translation>
    </message>
    <message>
        <source>Revert</source>
        <translation>Reverter</translation>
    </message>
    <message>
        <source>Drop the edits and show the values in force</source>
        <translation>Descartar as edições e mostrar os valores em vigor</translation>
    </message>
    <message>
        <source>link changed before the readback</source>
        <translation>o enlace mudou antes da leitura de volta</translation>
    </message>
    <message>
        <source>Greyed out: %1</source>
        <translation>Desativado: %1</translation>
    </message>
    <message>
        <source>not connected</source>
        <translation>não conectado</translation>
    </message>
    <message>
        <source>sent, waiting for the readback...</source>
        <translation>enviado, aguardando a leitura de volta...</translation>
    </message>
    <message>
        <source>no answer from the firmware after %1 attempts</source>
        <translation>sem resposta do firmware após %1 tentativas</translation>
    </message>
    <message>
        <source>no readback for this parameter</source>
        <translation>sem leitura de volta para este parâmetro</translation>
    </message>
    <message>
        <source>applied at t = %1 s</source>
        <translation>aplicado em t = %1 s</translation>
    </message>
    <message>
        <source>applied</source>
        <translation>aplicado</translation>
    </message>
    <message>
        <source>refused: %1</source>
        <translation>recusado: %1</translation>
    </message>
    <message>
        <source>invalid: %1</source>
        <translation>inválido: %1</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ParamWords</name>
    <message>
        <source>Control mode</source>
        <translation>Modo de controle</translation>
    </message>
    <message>
        <source>LQR alone, or LQR with the continuous or the discrete safety filter.</source>
        <translation>LQR sozinho, ou LQR com o filtro de segurança contínuo ou discreto.</translation>
    </message>
    <message>
        <source>LQR gain on alpha</source>
        <translation>Ganho LQR em alpha</translation>
    </message>
    <message>
        <source>Motor duty per radian of pendulum angle in u = -K x.</source>
        <translation>Ciclo de trabalho do motor por radiano de ângulo do pêndulo em u = -K x.</translation>
    </message>
    <message>
        <source>eq. 30</source>
        <translation>eq. 30</translation>
    </message>
    <message>
        <source>LQR gain on alpha rate</source>
        <translation>Ganho LQR na velocidade de alpha</translation>
    </message>
    <message>
        <source>Motor duty per rad/s of pendulum angular speed in u = -K x.</source>
        <translation>Ciclo de trabalho do motor por rad/s de velocidade angular do pêndulo em u = -K x.</translation>
    </message>
    <message>
        <source>LQR gain on wheel speed</source>
        <translation>Ganho LQR na velocidade da roda</translation>
    </message>
    <message>
        <source>Motor duty per rad/s of wheel speed in u = -K x.</source>
        <translation>Ciclo de trabalho do motor por rad/s de velocidade da roda em u = -K x.</translation>
    </message>
    <message>
        <source>Reference gain (feed-forward)</source>
        <translation>Ganho de referência (pré-alimentação)</translation>
    </message>
    <message>
        <source>Lower-case k1: multiplies the reference alpha_ref so that alpha follows it; not the LQR gain K1.</source>
        <translation>k1 minúsculo: multiplica a referência alpha_ref para que alpha a siga; não é o ganho LQR K1.</translation>
    </message>
    <message>
        <source>eq. 31</source>
        <translation>eq. 31</translation>
    </message>
    <message>
        <source>Discrete LQR gain on alpha</source>
        <translation>Ganho LQR discreto em alpha</translation>
    </message>
    <message>
        <source>The discrete controller&apos;s gain on the pendulum angle (used at the period Ts).</source>
        <translation>Ganho do controlador discreto no ângulo do pêndulo (usado no período Ts).</translation>
    </message>
    <message>
        <source>eq. 35</source>
        <translation>eq. 35</translation>
    </message>
    <message>
        <source>Discrete LQR gain on alpha rate</source>
        <translation>Ganho LQR discreto na velocidade de alpha</translation>
    </message>
    <message>
        <source>The discrete controller&apos;s gain on the pendulum angular speed.</source>
        <translation>Ganho do controlador discreto na velocidade angular do pêndulo.</translation>
    </message>
    <message>
        <source>Discrete LQR gain on wheel speed</source>
        <translation>Ganho LQR discreto na velocidade da roda</translation>
    </message>
    <message>
        <source>The discrete controller&apos;s gain on the wheel speed.</source>
        <translation>Ganho do controlador discreto na velocidade da roda.</translation>
    </message>
    <message>
        <source>Discrete reference gain</source>
        <translation>Ganho de referência discreto</translation>
    </message>
    <message>
        <source>Lower-case kd1: multiplies alpha_ref in the discrete controller.</source>
        <translation>kd1 minúsculo: multiplica alpha_ref no controlador discreto.</translation>
    </message>
    <message>
        <source>eq. 36</source>
        <translation>eq. 36</translation>
    </message>
    <message>
        <source>Barrier rate</source>
        <translation>Taxa da barreira</translation>
    </message>
    <message>
        <source>How fast the continuous safety filter lets h(x) approach zero: larger allows coming closer to the limit sooner.</source>
        <translation>Quão rápido o filtro de segurança contínuo deixa h(x) se aproximar de zero: maior permite chegar mais cedo perto do limite.</translation>
    </message>
    <message>
        <source>eqs. 15, 19</source>
        <translation>eqs. 15, 19</translation>
    </message>
    <message>
        <source>Barrier weight on alpha</source>
        <translation>Peso da barreira em alpha</translation>
    </message>
    <message>
        <source>Scales alpha^2 in the barrier h(x); with alpha_max it sets the size of the safe set.</source>
        <translation>Escala alpha^2 na barreira h(x); junto com alpha_max define o tamanho do conjunto seguro.</translation>
    </message>
    <message>
        <source>eq. 32</source>
        <translation>eq. 32</translation>
    </message>
    <message>
        <source>Barrier weight on alpha rate</source>
        <translation>Peso de alpha_dot</translation>
    </message>
    <message>
        <source>Scales alpha_dot^2 in h(x): larger makes fast motion towards the limit count as less safe.</source>
        <translation>Escala alpha_dot^2 em h(x): maior faz um movimento rápido em direção ao limite contar como menos seguro.</translation>
    </message>
    <message>
        <source>Angle limit</source>
        <translation>Limite de ângulo</translation>
    </message>
    <message>
        <source>The largest pendulum angle the safety filter allows, either side of upright.</source>
        <translation>O maior ângulo do pêndulo que o filtro de segurança permite, para qualquer lado da vertical.</translation>
    </message>
    <message>
        <source>eqs. 32, 37</source>
        <translation>eqs. 32, 37</translation>
    </message>
    <message>
        <source>Discrete barrier rate</source>
        <translation>Razão de decaimento discreta</translation>
    </message>
    <message>
        <source>Fraction of the remaining margin B_d the discrete filter lets be used up per step (0 to 1).</source>
        <translation>Fração da margem restante B_d que o filtro discreto deixa consumir a cada passo (0 a 1).</translation>
    </message>
    <message>
        <source>eqs. 27, 39</source>
        <translation>eqs. 27, 39</translation>
    </message>
    <message>
        <source>Safety filter start delay</source>
        <translation>Atraso de início do filtro</translation>
    </message>
    <message>
        <source>Seconds after arming before the safety filter starts acting (the LQR works alone until then).</source>
        <translation>Segundos após armar até o filtro de segurança começar a agir (até lá o LQR atua sozinho).</translation>
    </message>
    <message>
        <source>Input limit</source>
        <translation>Limite da entrada</translation>
    </message>
    <message>
        <source>Largest motor duty cycle sent, either sign (1 = full supply voltage).</source>
        <translation>Maior ciclo de trabalho enviado ao motor, em qualquer sinal (1 = tensão de alimentação plena).</translation>
    </message>
    <message>
        <source>Dead-zone compensation</source>
        <translation>Compensação de zona morta</translation>
    </message>
    <message>
        <source>Duty added in the sign of u to overcome the motor&apos;s static friction.</source>
        <translation>Ciclo de trabalho somado no sinal de u para vencer o atrito estático do motor.</translation>
    </message>
    <message>
        <source>Control period</source>
        <translation>Período de controle</translation>
    </message>
    <message>
        <source>Time between two control steps in the continuous modes.</source>
        <translation>Tempo entre dois passos de controle nos modos contínuos.</translation>
    </message>
    <message>
        <source>Discrete period Ts</source>
        <translation>Período discreto Ts</translation>
    </message>
    <message>
        <source>Sample time of the discrete controller and filter (the paper&apos;s Ts = 20 ms).</source>
        <translation>Período de amostragem do controlador e do filtro discretos (no artigo, Ts = 20 ms).</translation>
    </message>
    <message>
        <source>Telemetry every</source>
        <translation>Telemetria a cada</translation>
    </message>
    <message>
        <source>Send one telemetry frame every N control steps.</source>
        <translation>Envia um quadro de telemetria a cada N passos de controle.</translation>
    </message>
    <message>
        <source>Fallen angle</source>
        <translation>Ângulo de queda</translation>
    </message>
    <message>
        <source>Beyond this angle the supervisor declares the pendulum fallen and turns the motor off.</source>
        <translation>Além deste ângulo o supervisor declara o pêndulo caído e desliga o motor.</translation>
    </message>
    <message>
        <source>Wheel speed limit</source>
        <translation>Limite de velocidade da roda</translation>
    </message>
    <message>
        <source>Above this wheel speed the supervisor turns the motor off.</source>
        <translation>Acima desta velocidade da roda o supervisor desliga o motor.</translation>
    </message>
    <message>
        <source>Link timeout</source>
        <translation>Tempo limite do enlace</translation>
    </message>
    <message>
        <source>Without a heartbeat from this program for this long, the controller disarms.</source>
        <translation>Sem um sinal de vida (heartbeat) deste programa por este tempo, o controlador desarma.</translation>
    </message>
    <message>
        <source>QP iteration limit</source>
        <translation>Limite de iterações do QP</translation>
    </message>
    <message>
        <source>Most iterations the safety filter&apos;s QP solver may take per step.</source>
        <translation>Número máximo de iterações que o solver QP do filtro de segurança pode usar por passo.</translation>
    </message>
    <message>
        <source>QP tolerance</source>
        <translation>Tolerância do QP</translation>
    </message>
    <message>
        <source>How exactly the QP solver must meet its conditions before it stops.</source>
        <translation>Com que precisão o solver QP deve cumprir suas condições antes de parar.</translation>
    </message>
    <message>
        <source>How the controller gets the two speeds from the encoder angles: 1 = Kalman filter (a model-based estimate, smooth on the real encoders), 0 = backward Euler (the paper&apos;s difference of two readings; on the real encoders at the 1 ms period one count is 3 rad/s of pendulum speed and 26 rad/s of wheel speed, so u jumps between -1 and +1 at every step and the pendulum ends in a limit cycle).</source>
        <translation>Como o controlador obtém as duas velocidades a partir dos ângulos dos encoders: 1 = filtro de Kalman (uma estimativa baseada no modelo, suave nos encoders reais), 0 = Euler regressivo (a diferença de duas leituras do artigo; nos encoders reais, com período de 1 ms, uma contagem vale 3 rad/s de velocidade do pêndulo e 26 rad/s de velocidade da roda, então u salta entre -1 e +1 a cada passo e o pêndulo termina em um ciclo limite).</translation>
    </message>
    <message>
        <source>Robust safety filter</source>
        <translation>Filtro de segurança robusto</translation>
    </message>
    <message>
        <source>1 = tighten the barrier condition by a bound on the Kalman filter&apos;s estimation error, so the true angle stays inside the limit, not only the estimate; 0 = the paper&apos;s condition. Acts with the Kalman filter only.</source>
        <translation>1 = aperta a condição da barreira por um limite do erro de estimação do filtro de Kalman, de modo que o ângulo verdadeiro fique dentro do limite, não só a estimativa; 0 = a condição do artigo. Atua apenas com o filtro de Kalman.</translation>
    </message>
    <message>
        <source>Robust margin (sigmas)</source>
        <translation>Margem robusta (sigmas)</translation>
    </message>
    <message>
        <source>How many standard deviations of the estimation error the robust safety filter covers: larger is safer and keeps the pendulum further from the limit.</source>
        <translation>Quantos desvios-padrão do erro de estimação o filtro de segurança robusto cobre: maior é mais seguro e mantém o pêndulo mais longe do limite.</translation>
    </message>
    <message>
        <source>Speeds from</source>
        <translation>Velocidades por</translation>
    </message>
    <message>
        <source>Kalman filter</source>
        <translation>filtro de Kalman</translation>
    </message>
    <message>
        <source>backward Euler (paper)</source>
        <translation>Euler regressivo (artigo)</translation>
    </message>
    <message>
        <source>off (paper)</source>
        <translation>desligado (artigo)</translation>
    </message>
    <message>
        <source>on</source>
        <translation>ligado</translation>
    </message>
    <message>
        <source>Barrier</source>
        <translation>Barreira</translation>
    </message>
    <message>
        <source>1 = exponential CBF on the angle limit: u stays a smooth function of the state while the filter acts (no bang-bang at the limit), and it allows for the dead zone and the model error below; 0 = the paper&apos;s barrier (eq. 32 / eq. 37).</source>
        <translation>1 = CBF exponencial no limite do ângulo: u continua uma função suave do estado enquanto o filtro age (sem bang-bang no limite) e considera a zona morta e o erro de modelo abaixo; 0 = a barreira do artigo (eq. 32 / eq. 37).</translation>
    </message>
    <message>
        <source>docs/model.md</source>
        <translation>docs/model.md</translation>
    </message>
    <message>
        <source>Approach rate</source>
        <translation>Taxa de aproximação</translation>
    </message>
    <message>
        <source>Exponential CBF: the pendulum may approach the limit at most this many times its distance from it per second; gamma (gamma_d) is the rate of the second stage.</source>
        <translation>CBF exponencial: o pêndulo pode se aproximar do limite no máximo esta quantidade de vezes a sua distância dele por segundo; gamma (gamma_d) é a taxa do segundo estágio.</translation>
    </message>
    <message>
        <source>Model error covered</source>
        <translation>Erro de modelo coberto</translation>
    </message>
    <message>
        <source>Exponential CBF: the relative error of every plant parameter it allows for (0.1 = +-10 %); larger is safer on a poorly known rig and keeps the pendulum further from the limit.</source>
        <translation>CBF exponencial: o erro relativo de cada parâmetro da planta que ela considera (0,1 = +-10 %); maior é mais seguro numa bancada mal conhecida e mantém o pêndulo mais longe do limite.</translation>
    </message>
    <message>
        <source>exponential CBF</source>
        <translation>CBF exponencial</translation>
    </message>
    <message>
        <source>paper (eq. 32 / 37)</source>
        <translation>artigo (eq. 32 / 37)</translation>
    </message>
</context>
<context>
    <name>rwp::ui::PhasePortrait</name>
    <message>
        <source>safe set h(x) ≥ 0 (outside hatched, eq. 32)</source>
        <translation>conjunto seguro h(x) ≥ 0 (fora: hachurado, eq. 32)</translation>
    </message>
    <message>
        <source>trajectory, last %1 s (fainter = older)</source>
        <translation>trajetória, últimos %1 s (mais claro = mais antigo)</translation>
    </message>
    <message>
        <source>now (arrow: direction)</source>
        <translation>agora (seta: sentido)</translation>
    </message>
    <message>
        <source>|alpha| = alpha_max: B_d = 0 (outside hatched, eq. 37)</source>
        <translation>|alpha| = alpha_max: B_d = 0 (fora: hachurado, eq. 37)</translation>
    </message>
    <message>
        <source>h(x) ≥ 0 (not enforced in LQR only, eq. 32)</source>
        <translation>h(x) ≥ 0 (não imposto em só LQR, eq. 32)</translation>
    </message>
    <message>
        <source>alpha_max = %1 %2
boundary: |alpha| = alpha_max (B_d = 0)</source>
        <translation>alpha_max = %1 %2
fronteira: |alpha| = alpha_max (B_d = 0)</translation>
    </message>
    <message>
        <source>alpha_max = %1 %2,  c2 = %3 s²
boundary: alpha² + c2·alpha_dot² = alpha_max²</source>
        <translation>alpha_max = %1 %2,  c2 = %3 s²
fronteira: alpha² + c2·alpha_dot² = alpha_max²</translation>
    </message>
    <message>
        <source>Show the measurement next to the estimate (encoder angle, backward-Euler rate)</source>
        <translation>Mostrar a medição ao lado da estimativa (ângulo do encoder, taxa por Euler regressivo)</translation>
    </message>
    <message>
        <source>The trajectory is the state the controller used: the Kalman filter&apos;s estimate, or the backward-Euler difference when that estimator is chosen. The dots are what the encoder gives, the angle against its difference over one tick: the spread of the dots along alpha_dot is the speed noise the filter removes.</source>
        <translation>A trajetória é o estado que o controlador usou: a estimativa do filtro de Kalman, ou a diferença por Euler regressivo quando esse estimador é escolhido. Os pontos são o que o encoder dá, o ângulo contra a sua diferença em um passo: o espalhamento dos pontos ao longo de alpha_dot é o ruído de velocidade que o filtro remove.</translation>
    </message>
    <message>
        <source>measured: encoder angle, backward-Euler rate</source>
        <translation>medido: ângulo do encoder, taxa por Euler regressivo</translation>
    </message>
</context>
<context>
    <name>rwp::ui::PlainWords</name>
    <message>
        <source>link to the host lost (no valid frame for link_timeout)</source>
        <translation>enlace com o computador perdido (nenhum quadro válido durante link_timeout)</translation>
    </message>
    <message>
        <source>pendulum fell over (|alpha| &gt; fallen_alpha)</source>
        <translation>o pêndulo caiu (|alpha| &gt; fallen_alpha)</translation>
    </message>
    <message>
        <source>wheel too fast (|theta_dot| &gt; wheel_overspeed)</source>
        <translation>roda rápida demais (|theta_dot| &gt; wheel_overspeed)</translation>
    </message>
    <message>
        <source>sensor reading not a number</source>
        <translation>leitura do sensor não é um número</translation>
    </message>
    <message>
        <source>controller output not a number</source>
        <translation>saída do controlador não é um número</translation>
    </message>
    <message>
        <source>controller was reset by its watchdog</source>
        <translation>o controlador foi reiniciado pelo watchdog</translation>
    </message>
    <message>
        <source>control step took longer than its period</source>
        <translation>um passo de controle demorou mais que o seu período</translation>
    </message>
    <message>
        <source>unknown fault bits 0x%1</source>
        <translation>bits de falha desconhecidos 0x%1</translation>
    </message>
    <message>
        <source>Disarmed: motor off</source>
        <translation>Desarmado: motor desligado</translation>
    </message>
    <message>
        <source>Armed: controller drives the motor</source>
        <translation>Armado: o controlador aciona o motor</translation>
    </message>
    <message>
        <source>Fault latched: motor off until the fault is cleared</source>
        <translation>Falha travada: motor desligado até a falha ser limpa</translation>
    </message>
    <message>
        <source>unknown state</source>
        <translation>estado desconhecido</translation>
    </message>
    <message>
        <source>DISARMED</source>
        <translation>DESARMADO</translation>
    </message>
    <message>
        <source>ARMED</source>
        <translation>ARMADO</translation>
    </message>
    <message>
        <source>FAULT</source>
        <translation>FALHA</translation>
    </message>
    <message>
        <source>LQR only</source>
        <translation>Só LQR</translation>
    </message>
    <message>
        <source>LQR + continuous CBF</source>
        <translation>LQR + CBF contínua</translation>
    </message>
    <message>
        <source>LQR + discrete CBF</source>
        <translation>LQR + CBF discreta</translation>
    </message>
    <message>
        <source>unknown mode</source>
        <translation>modo desconhecido</translation>
    </message>
    <message>
        <source>Disconnected</source>
        <translation>Desconectado</translation>
    </message>
    <message>
        <source>Connecting</source>
        <translation>Conectando</translation>
    </message>
    <message>
        <source>Handshaking</source>
        <translation>Negociando</translation>
    </message>
    <message>
        <source>Connected</source>
        <translation>Conectado</translation>
    </message>
    <message>
        <source>Version mismatch</source>
        <translation>Versão incompatível</translation>
    </message>
    <message>
        <source>Link lost</source>
        <translation>Enlace perdido</translation>
    </message>
    <message>
        <source>solved</source>
        <translation>resolvido</translation>
    </message>
    <message>
        <source>iteration limit</source>
        <translation>limite de iterações</translation>
    </message>
    <message>
        <source>infeasible</source>
        <translation>inviável</translation>
    </message>
    <message>
        <source>not finite</source>
        <translation>não finito</translation>
    </message>
    <message>
        <source>pendulum fell over (|alpha| &gt; fallen_alpha = %1 rad)</source>
        <translation>o pêndulo caiu (|alpha| &gt; fallen_alpha = %1 rad)</translation>
    </message>
    <message>
        <source>wheel too fast (|theta_dot| &gt; wheel_overspeed = %1 rad/s)</source>
        <translation>roda rápida demais (|theta_dot| &gt; wheel_overspeed = %1 rad/s)</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ReferenceEditor</name>
    <message>
        <source>Reference alpha_ref</source>
        <translation>Referência alpha_ref</translation>
    </message>
    <message>
        <source>Pulse list</source>
        <translation>Lista de pulsos</translation>
    </message>
    <message>
        <source>Periodic</source>
        <translation>Periódica</translation>
    </message>
    <message>
        <source>Pulses of alpha_ref; overlapping pulses add up (at most %1)</source>
        <translation>Pulsos de alpha_ref; pulsos sobrepostos se somam (no máximo %1)</translation>
    </message>
    <message>
        <source>Add</source>
        <translation>Adicionar</translation>
    </message>
    <message>
        <source>Remove</source>
        <translation>Remover</translation>
    </message>
    <message>
        <source>Paper pulses</source>
        <translation>Pulsos do artigo</translation>
    </message>
    <message>
        <source>+0.14, -0.14, +0.14, -0.14 rad at 2, 4, 6, 8 s, 0.2 s wide</source>
        <translation>+0.14, -0.14, +0.14, -0.14 rad em 2, 4, 6, 8 s, com 0.2 s de largura</translation>
    </message>
    <message>
        <source>First pulse [s], 0 ... 3600</source>
        <translation>Primeiro pulso [s], 0 ... 3600</translation>
    </message>
    <message>
        <source>Period [s], &gt; width</source>
        <translation>Período [s], &gt; largura</translation>
    </message>
    <message>
        <source>Pulse width [s], &gt; 0</source>
        <translation>Largura do pulso [s], &gt; 0</translation>
    </message>
    <message>
        <source>Amplitude, |a| &lt;= 0.5 rad</source>
        <translation>Amplitude, |a| &lt;= 0.5 rad</translation>
    </message>
    <message>
        <source>alternate sign</source>
        <translation>alternar sinal</translation>
    </message>
    <message>
        <source>unbounded</source>
        <translation>sem limite</translation>
    </message>
    <message>
        <source>every [s]</source>
        <translation>a cada [s]</translation>
    </message>
    <message>
        <source>start [s]</source>
        <translation>início [s]</translation>
    </message>
    <message>
        <source>width [s]</source>
        <translation>largura [s]</translation>
    </message>
    <message>
        <source>count</source>
        <translation>quantidade</translation>
    </message>
    <message>
        <source>t [s] from Send</source>
        <translation>t [s] desde o envio</translation>
    </message>
    <message>
        <source>Send reference</source>
        <translation>Enviar referência</translation>
    </message>
    <message>
        <source>Start this program now (t = 0 at the tick it takes effect)</source>
        <translation>Iniciar este programa agora (t = 0 no passo em que entra em vigor)</translation>
    </message>
    <message>
        <source>amplitude [%1]</source>
        <translation>amplitude [%1]</translation>
    </message>
    <message>
        <source>start is not a number</source>
        <translation>o início não é um número</translation>
    </message>
    <message>
        <source>period is not a number</source>
        <translation>o período não é um número</translation>
    </message>
    <message>
        <source>width is not a number</source>
        <translation>a largura não é um número</translation>
    </message>
    <message>
        <source>amplitude is not a number</source>
        <translation>a amplitude não é um número</translation>
    </message>
    <message>
        <source>at most %1 pulses</source>
        <translation>no máximo %1 pulsos</translation>
    </message>
    <message>
        <source>row %1: not a number</source>
        <translation>linha %1: não é um número</translation>
    </message>
    <message>
        <source>width must be &gt; 0</source>
        <translation>a largura deve ser &gt; 0</translation>
    </message>
    <message>
        <source>period must be &gt; width</source>
        <translation>o período deve ser &gt; largura</translation>
    </message>
    <message>
        <source>|amplitude| must be &lt;= %1 %2</source>
        <translation>|amplitude| deve ser &lt;= %1 %2</translation>
    </message>
    <message>
        <source>row %1: width must be &gt; 0</source>
        <translation>linha %1: a largura deve ser &gt; 0</translation>
    </message>
    <message>
        <source>row %1: |amplitude| must be &lt;= %2 %3</source>
        <translation>linha %1: |amplitude| deve ser &lt;= %2 %3</translation>
    </message>
    <message>
        <source>times must be within 0 ... %1 s</source>
        <translation>os tempos devem estar entre 0 ... %1 s</translation>
    </message>
    <message>
        <source>not connected</source>
        <translation>não conectado</translation>
    </message>
    <message>
        <source>sent...</source>
        <translation>enviado...</translation>
    </message>
    <message>
        <source>running since t = %1 s</source>
        <translation>em execução desde t = %1 s</translation>
    </message>
    <message>
        <source>running</source>
        <translation>em execução</translation>
    </message>
    <message>
        <source>refused: %1</source>
        <translation>recusado: %1</translation>
    </message>
    <message>
        <source>a recording takes no commands</source>
        <translation>uma gravação não aceita comandos</translation>
    </message>
    <message>
        <source>ended by t = %1 s (started at t = %2 s)</source>
        <translation>já terminado em t = %1 s (iniciado em t = %2 s)</translation>
    </message>
    <message>
        <source>ended at t = %1 s (started at t = %2 s); Send reference runs it again</source>
        <translation>terminou em t = %1 s (iniciado em t = %2 s); Enviar referência o executa de novo</translation>
    </message>
    <message>
        <source>ended at t = %1 s; Send reference runs it again</source>
        <translation>terminou em t = %1 s; Enviar referência o executa de novo</translation>
    </message>
</context>
<context>
    <name>rwp::ui::ReplayBar</name>
    <message>
        <source>Replay</source>
        <translation>Reprodução</translation>
    </message>
    <message>
        <source>Replay:</source>
        <translation>Reproduzir:</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pausar</translation>
    </message>
    <message>
        <source>Play or pause the recording (the plots keep what was shown)</source>
        <translation>Reproduzir ou pausar a gravação (os gráficos mantêm o que foi mostrado)</translation>
    </message>
    <message>
        <source>Playback speed: recorded seconds per second</source>
        <translation>Velocidade de reprodução: segundos gravados por segundo</translation>
    </message>
    <message>
        <source>%1x</source>
        <translation>%1x</translation>
    </message>
    <message>
        <source>Where the replay is in the file; drag or click to jump there</source>
        <translation>Posição da reprodução no arquivo; arraste ou clique para ir até lá</translation>
    </message>
    <message>
        <source>Time of the newest replayed sample / duration of the file</source>
        <translation>Instante da amostra reproduzida mais recente / duração do arquivo</translation>
    </message>
    <message>
        <source>%1 / %2</source>
        <translation>%1 / %2</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Reproduzir</translation>
    </message>
</context>
<context>
    <name>rwp::ui::RunSummary</name>
    <message>
        <source>duration: %1 s (%2 samples)
</source>
        <translation>duração: %1 s (%2 amostras)
</translation>
    </message>
    <message>
        <source>max |alpha|: %1 %2
</source>
        <translation>máx. |alpha|: %1 %2
</translation>
    </message>
    <message>
        <source>time outside the safe set (barrier &lt; 0): %1 s (%2 %)
</source>
        <translation>tempo fora do conjunto seguro (barreira &lt; 0): %1 s (%2 %)
</translation>
    </message>
    <message>
        <source>safety filter changed u: %1 % of ticks (%2)
</source>
        <translation>o filtro de segurança alterou u: %1 % dos passos (%2)
</translation>
    </message>
    <message>
        <source>QP iterations: mean %1, max %2; not solved: %3
</source>
        <translation>iterações do QP: média %1, máx. %2; não resolvidos: %3
</translation>
    </message>
    <message>
        <source>max control-loop time: %1 us
</source>
        <translation>tempo máx. do laço de controle: %1 us
</translation>
    </message>
    <message>
        <source>faults: %1</source>
        <translation>falhas: %1</translation>
    </message>
    <message>
        <source>none</source>
        <translation>nenhuma</translation>
    </message>
</context>
<context>
    <name>rwp::ui::SafetyBar</name>
    <message>
        <source>Safety</source>
        <translation>Segurança</translation>
    </message>
    <message>
        <source>STOP</source>
        <translation>PARAR</translation>
    </message>
    <message>
        <source>Disarm now: motor output 0 (Esc)</source>
        <translation>Desarmar agora: saída do motor 0 (Esc)</translation>
    </message>
    <message>
        <source>Arm</source>
        <translation>Armar</translation>
    </message>
    <message>
        <source>Let the controller drive the motor (Ctrl+Shift+A)</source>
        <translation>Deixar o controlador acionar o motor (Ctrl+Shift+A)</translation>
    </message>
    <message>
        <source>Disarm</source>
        <translation>Desarmar</translation>
    </message>
    <message>
        <source>Motor output 0 (Esc also disarms)</source>
        <translation>Saída do motor 0 (Esc também desarma)</translation>
    </message>
    <message>
        <source>Clear fault</source>
        <translation>Limpar falha</translation>
    </message>
    <message>
        <source>Clear latched faults once their cause is gone (Ctrl+Shift+C)</source>
        <translation>Limpar as falhas travadas depois que a causa sumir (Ctrl+Shift+C)</translation>
    </message>
    <message>
        <source>Live</source>
        <translation>Ao vivo</translation>
    </message>
    <message>
        <source>Scroll with the newest sample; off = frozen view (Space). Data keeps coming in.</source>
        <translation>Rolar com a amostra mais recente; desligado = vista congelada (Espaço). Os dados continuam chegando.</translation>
    </message>
    <message>
        <source> window </source>
        <translation> janela </translation>
    </message>
    <message>
        <source>Length of the scrolling window (the history keeps 12 min)</source>
        <translation>Duração da janela rolante (o histórico guarda 12 min)</translation>
    </message>
    <message>
        <source> units </source>
        <translation> unidade </translation>
    </message>
    <message>
        <source>Angle unit everywhere (Ctrl+U)</source>
        <translation>Unidade de ângulo em toda a janela (Ctrl+U)</translation>
    </message>
    <message>
        <source>WAITING</source>
        <translation>AGUARDANDO</translation>
    </message>
    <message>
        <source>NO LINK</source>
        <translation>SEM ENLACE</translation>
    </message>
    <message>
        <source>Connected; no telemetry has arrived yet</source>
        <translation>Conectado; nenhuma telemetria chegou ainda</translation>
    </message>
    <message>
        <source>Not connected to a controller or the demo</source>
        <translation>Não conectado a um controlador nem à demo</translation>
    </message>
    <message>
        <source>  ⚠ fault: %1</source>
        <translation>  ⚠ falha: %1</translation>
    </message>
    <message>
        <source>no fault</source>
        <translation>nenhuma falha</translation>
    </message>
    <message>
        <source>STOPPING</source>
        <translation>PARANDO</translation>
    </message>
    <message>
        <source>LINK LOST</source>
        <translation>ENLACE PERDIDO</translation>
    </message>
    <message>
        <source>REPLAY</source>
        <translation>REPRODUÇÃO</translation>
    </message>
    <message>
        <source>a recording is shown: no board is connected</source>
        <translation>mostrando uma gravação: nenhuma placa conectada</translation>
    </message>
    <message>
        <source>link lost: the board stops the motor by itself after link_timeout; state unknown</source>
        <translation>enlace perdido: a placa para o motor após link_timeout; estado incerto</translation>
    </message>
    <message>
        <source>%1
link_timeout in force: %2 s</source>
        <translation>%1
link_timeout em vigor: %2 s</translation>
    </message>
</context>
<context>
    <name>rwp::ui::Session</name>
    <message>
        <source>recording: %1</source>
        <translation>gravação: %1</translation>
    </message>
    <message>
        <source>no port given</source>
        <translation>nenhuma porta informada</translation>
    </message>
    <message>
        <source>%1: cannot be read</source>
        <translation>%1: não pode ser lido</translation>
    </message>
    <message>
        <source>cannot open the recording %1</source>
        <translation>não foi possível abrir a gravação %1</translation>
    </message>
    <message>
        <source>no link</source>
        <translation>sem enlace</translation>
    </message>
    <message>
        <source>firmware: %1</source>
        <translation>firmware: %1</translation>
    </message>
    <message>
        <source>link: %1</source>
        <translation>enlace: %1</translation>
    </message>
    <message>
        <source>the source&apos;s clock restarted: plot history cleared</source>
        <translation>o relógio da fonte reiniciou: histórico dos gráficos apagado</translation>
    </message>
    <message>
        <source>recording not started: %1</source>
        <translation>gravação não iniciada: %1</translation>
    </message>
    <message>
        <source>nothing to record: not connected</source>
        <translation>nada a gravar: não conectado</translation>
    </message>
    <message>
        <source>cannot create the recording folder %1</source>
        <translation>não foi possível criar a pasta de gravações %1</translation>
    </message>
    <message>
        <source>recording to %1</source>
        <translation>gravando em %1</translation>
    </message>
    <message>
        <source>recording %1 failed: %2</source>
        <translation>a gravação %1 falhou: %2</translation>
    </message>
    <message>
        <source>recorded %1 (%2 samples, %3)</source>
        <translation>gravado %1 (%2 amostras, %3)</translation>
    </message>
    <message>
        <source>nothing to export yet</source>
        <translation>nada a exportar ainda</translation>
    </message>
    <message>
        <source>%1 samples were dropped while writing %2</source>
        <translation>%1 amostras foram descartadas ao gravar %2</translation>
    </message>
    <message>
        <source>exported %1 samples (%2 ... %3 s) to %4</source>
        <translation>exportadas %1 amostras (%2 ... %3 s) para %4</translation>
    </message>
    <message>
        <source>after the link loss: %1</source>
        <translation>após a perda do enlace: %1</translation>
    </message>
    <message>
        <source>recording %1 ended at the link loss, nothing after it appended: %2. Start a new recording for this board.</source>
        <translation>gravação %1 encerrada na perda do enlace, nada depois dela acrescentado: %2. Inicie uma nova gravação para esta placa.</translation>
    </message>
</context>
<context>
    <name>rwp::ui::SignalPlots</name>
    <message>
        <source>alpha_ref (reference)</source>
        <translation>alpha_ref (referência)</translation>
    </message>
    <message>
        <source>alpha (pendulum)</source>
        <translation>alpha (pêndulo)</translation>
    </message>
    <message>
        <source>±alpha_max (hatched: unsafe)</source>
        <translation>±alpha_max (hachurado: inseguro)</translation>
    </message>
    <message>
        <source>0 (below: unsafe)</source>
        <translation>0 (abaixo: inseguro)</translation>
    </message>
    <message>
        <source>u (to the motor)</source>
        <translation>u (para o motor)</translation>
    </message>
    <message>
        <source>u_nom (LQR alone)</source>
        <translation>u_nom (só o LQR)</translation>
    </message>
    <message>
        <source>filter changed u</source>
        <translation>filtro alterou u</translation>
    </message>
    <message>
        <source>±u_max</source>
        <translation>±u_max</translation>
    </message>
    <message>
        <source>theta_dot (wheel)</source>
        <translation>theta_dot (roda)</translation>
    </message>
    <message>
        <source>B_d (margin, eq. 37)</source>
        <translation>B_d (margem, eq. 37)</translation>
    </message>
    <message>
        <source>h(x) (margin, eq. 32)</source>
        <translation>h(x) (margem, eq. 32)</translation>
    </message>
    <message>
        <source>u [duty]</source>
        <translation>u [ciclo de trabalho]</translation>
    </message>
    <message>
        <source>voltage = u × %1 V [V]</source>
        <translation>tensão = u × %1 V [V]</translation>
    </message>
    <message>
        <source>wheel [%1/s]</source>
        <translation>roda [%1/s]</translation>
    </message>
    <message>
        <source>RWP Bench signals</source>
        <translation>Sinais do RWP Bench</translation>
    </message>
    <message>
        <source>SVG needs Qt Svg (qt6-svg-dev), which this build lacks; use PNG or PDF</source>
        <translation>SVG exige o Qt Svg (qt6-svg-dev), ausente nesta compilação; use PNG ou PDF</translation>
    </message>
    <message>
        <source>unknown format &apos;.%1&apos; (use .png, .pdf or .svg)</source>
        <translation>formato desconhecido &apos;.%1&apos; (use .png, .pdf ou .svg)</translation>
    </message>
    <message>
        <source>could not write %1</source>
        <translation>não foi possível gravar %1</translation>
    </message>
    <message>
        <source>PAUSED VIEW: data keeps coming in; double-click or Space for live</source>
        <translation>VISTA PAUSADA: os dados continuam chegando; clique duplo ou Espaço para ao vivo</translation>
    </message>
</context>
<context>
    <name>rwp::ui::StartPage</name>
    <message>
        <source>Reaction wheel pendulum: LQR kept safe by a control barrier function.</source>
        <translation>Pêndulo de roda de reação: LQR mantido seguro por uma função de barreira de controle.</translation>
    </message>
    <message>
        <source>Pick a controller to connect to (a Teensy is marked with a star), or start the offline demo (the same controller on a simulated pendulum).</source>
        <translation>Escolha um controlador para conectar (um Teensy é marcado com uma estrela) ou inicie a demonstração offline (o mesmo controlador em um pêndulo simulado).</translation>
    </message>
    <message>
        <source>A serial port or a PTY: rwp-fw-sil and rwp-fw-qemu print theirs as &apos;serial: /dev/pts/N&apos;</source>
        <translation>Uma porta serial ou um PTY: rwp-fw-sil e rwp-fw-qemu mostram o seu como &apos;serial: /dev/pts/N&apos;</translation>
    </message>
    <message>
        <source>or type a path: /dev/ttyACM0, /dev/pts/N</source>
        <translation>ou digite um caminho: /dev/ttyACM0, /dev/pts/N</translation>
    </message>
    <message>
        <source>Connect</source>
        <translation>Conectar</translation>
    </message>
    <message>
        <source>Start offline demo</source>
        <translation>Iniciar demonstração offline</translation>
    </message>
    <message>
        <source>Open recording...</source>
        <translation>Abrir gravação...</translation>
    </message>
    <message>
        <source>Teensy (USB VID 0x16C0)</source>
        <translation>Teensy (USB VID 0x16C0)</translation>
    </message>
    <message>
        <source>no serial ports found (type a PTY path below)</source>
        <translation>nenhuma porta serial encontrada (digite abaixo o caminho de um PTY)</translation>
    </message>
    <message>
        <source>⚠ %1</source>
        <translation>⚠ %1</translation>
    </message>
</context>
<context>
    <name>rwp::ui::StatusStats</name>
    <message>
        <source>Telemetry frames received per second. The controller sends one per control step: about 1000/s at the 1 ms period of the continuous modes, about 50/s in the discrete CBF mode, whose period is Ts = 20 ms. Both are normal.</source>
        <translation>Quadros de telemetria recebidos por segundo. O controlador envia um por passo de controle: cerca de 1000/s no período de 1 ms dos modos contínuos, cerca de 50/s no modo CBF discreta, cujo período é Ts = 20 ms. Ambos são normais.</translation>
    </message>
    <message>
        <source>Frames that arrived damaged (wrong checksum, length or encoding) and were thrown away. Should stay 0; a growing count points to the USB cable or a noisy connection.</source>
        <translation>Quadros que chegaram danificados (checksum, comprimento ou codificação errados) e foram descartados. Deve ficar em 0; uma contagem crescente aponta para o cabo USB ou uma conexão ruidosa.</translation>
    </message>
    <message>
        <source>Frames that never arrived: counted from gaps in their sequence numbers. A few after connecting are normal; a steady rise means the computer cannot keep up.</source>
        <translation>Quadros que nunca chegaram: contados pelas lacunas nos números de sequência. Alguns logo após conectar são normais; um aumento constante significa que o computador não está dando conta.</translation>
    </message>
    <message>
        <source>Firmware drops: frames the controller could not send because its send buffer was full (the computer read too slowly). Control is not affected, only the plots miss samples.</source>
        <translation>Descartes do firmware: quadros que o controlador não pôde enviar porque o buffer de envio estava cheio (o computador leu devagar demais). O controle não é afetado; só faltam amostras nos gráficos.</translation>
    </message>
    <message>
        <source>Iterations the safety filter&apos;s quadratic program (QP) needed per control step over the last second: mean / maximum. 0 means the LQR input was already safe; the maximum must stay below the iteration limit.</source>
        <translation>Iterações que o programa quadrático (QP) do filtro de segurança precisou por passo de controle no último segundo: média / máximo. 0 significa que a entrada do LQR já era segura; o máximo deve ficar abaixo do limite de iterações.</translation>
    </message>
    <message>
        <source>Time one control step takes on the controller: last / maximum [µs]. It must stay well below the control period.</source>
        <translation>Tempo que um passo de controle leva no controlador: último / máximo [µs]. Deve ficar bem abaixo do período de controle.</translation>
    </message>
    <message>
        <source>Round-trip time: how long the controller takes to answer a heartbeat, last / maximum [ms]. Tens of ms over USB are normal.</source>
        <translation>Tempo de ida e volta: quanto o controlador demora para responder a um heartbeat, último / máximo [ms]. Dezenas de ms via USB são normais.</translation>
    </message>
    <message>
        <source>How many seconds of samples are held for the plots (up to 12 min at 1 kHz).</source>
        <translation>Quantos segundos de amostras são guardados para os gráficos (até 12 min a 1 kHz).</translation>
    </message>
    <message>
        <source>not connected</source>
        <translation>não conectado</translation>
    </message>
    <message>
        <source>%1 frames/s</source>
        <translation>%1 quadros/s</translation>
    </message>
    <message>
        <source> (period %1 ms)</source>
        <translation> (período %1 ms)</translation>
    </message>
    <message>
        <source>damaged %1</source>
        <translation>danificados %1</translation>
    </message>
    <message>
        <source>lost %1</source>
        <translation>perdidos %1</translation>
    </message>
    <message>
        <source>firmware drops %1</source>
        <translation>descartes do firmware %1</translation>
    </message>
    <message>
        <source>QP iterations %1 / %2</source>
        <translation>iterações QP %1 / %2</translation>
    </message>
    <message>
        <source>step %1 / %2 µs</source>
        <translation>passo %1 / %2 µs</translation>
    </message>
    <message>
        <source>round trip %1 / %2 ms</source>
        <translation>ida e volta %1 / %2 ms</translation>
    </message>
    <message>
        <source>round trip —</source>
        <translation>ida e volta —</translation>
    </message>
    <message>
        <source>history %1 s</source>
        <translation>histórico %1 s</translation>
    </message>
</context>
</TS>
